/* PID 1 of the qemu guest that runs capstep's CAN tests against a real kernel CAN stack:
 * mounts the pseudo file systems, loads the CAN modules listed in /modules.load (in order, with
 * finit_module), creates and raises vcan0 over rtnetlink, runs /test with the arguments in
 * /test.args, prints "VCAN-QEMU: exit=<rc>" and reports rc through qemu's isa-debug-exit port.
 * Built static: gcc -O2 -static -s -o vcan_init vcan_init.c */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/io.h>
#include <sys/mount.h>
#include <sys/reboot.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

static void finish(int rc) {
  printf("VCAN-QEMU: exit=%d\n", rc);
  fflush(stdout);
  sync();
  if (ioperm(0xf4, 4, 1) == 0) outb((unsigned char)rc, 0xf4);
  reboot(RB_POWER_OFF);
  for (;;) pause();
}

static int load_modules(void) {
  FILE* f = fopen("/modules.load", "r");
  if (!f) return 0;
  char path[256];
  while (fgets(path, sizeof path, f)) {
    path[strcspn(path, "\r\n")] = 0;
    if (!path[0]) continue;
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0 || syscall(SYS_finit_module, fd, "", 0) != 0) {
      if (errno != EEXIST) {
        fprintf(stderr, "vcan_init: loading %s failed: %s\n", path, strerror(errno));
        fclose(f);
        return -1;
      }
    }
    if (fd >= 0) close(fd);
  }
  fclose(f);
  return 0;
}

static void add_attr(struct nlmsghdr* n, unsigned short type, const void* data, int len) {
  struct rtattr* rta = (struct rtattr*)((char*)n + NLMSG_ALIGN(n->nlmsg_len));
  rta->rta_type = type;
  rta->rta_len = (unsigned short)RTA_LENGTH(len);
  if (len) memcpy(RTA_DATA(rta), data, (size_t)len);
  n->nlmsg_len = NLMSG_ALIGN(n->nlmsg_len) + RTA_ALIGN(rta->rta_len);
}

static int create_vcan0(void) {
  struct {
    struct nlmsghdr n;
    struct ifinfomsg i;
    char buf[512];
  } req;
  memset(&req, 0, sizeof req);
  req.n.nlmsg_len = NLMSG_LENGTH(sizeof(struct ifinfomsg));
  req.n.nlmsg_type = RTM_NEWLINK;
  req.n.nlmsg_flags = NLM_F_REQUEST | NLM_F_CREATE | NLM_F_EXCL | NLM_F_ACK;
  req.i.ifi_family = AF_UNSPEC;
  req.i.ifi_flags = IFF_UP;
  req.i.ifi_change = IFF_UP;
  add_attr(&req.n, IFLA_IFNAME, "vcan0", 6);
  struct rtattr* linkinfo = (struct rtattr*)((char*)&req.n + NLMSG_ALIGN(req.n.nlmsg_len));
  add_attr(&req.n, IFLA_LINKINFO, NULL, 0);
  add_attr(&req.n, IFLA_INFO_KIND, "vcan", 4);
  linkinfo->rta_len = (unsigned short)((char*)&req.n + req.n.nlmsg_len - (char*)linkinfo);
  int s = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (s < 0) return -1;
  struct sockaddr_nl kernel = {.nl_family = AF_NETLINK};
  if (sendto(s, &req, req.n.nlmsg_len, 0, (struct sockaddr*)&kernel, sizeof kernel) < 0) {
    close(s);
    return -1;
  }
  char reply[1024];
  ssize_t r = recv(s, reply, sizeof reply, 0);
  close(s);
  if (r < (ssize_t)sizeof(struct nlmsghdr)) return -1;
  struct nlmsghdr* h = (struct nlmsghdr*)reply;
  if (h->nlmsg_type == NLMSG_ERROR) {
    struct nlmsgerr* e = (struct nlmsgerr*)NLMSG_DATA(h);
    if (e->error != 0) {
      fprintf(stderr, "vcan_init: RTM_NEWLINK vcan0: %s\n", strerror(-e->error));
      return -1;
    }
  }
  return 0;
}

int main(void) {
  mount("proc", "/proc", "proc", 0, NULL);
  mount("sysfs", "/sys", "sysfs", 0, NULL);
  mount("devtmpfs", "/dev", "devtmpfs", 0, NULL);
  mount("tmpfs", "/tmp", "tmpfs", 0, NULL);
  setvbuf(stdout, NULL, _IOLBF, 0);
  if (load_modules() != 0) finish(120);
  if (create_vcan0() != 0) finish(121);
  char args[1024] = {0};
  FILE* fa = fopen("/test.args", "r");
  if (fa) {
    size_t n = fread(args, 1, sizeof args - 1, fa);
    args[n] = 0;
    fclose(fa);
  }
  char* argv[64];
  int argc = 0;
  argv[argc++] = "/test";
  for (char* tok = strtok(args, " \n"); tok && argc < 63; tok = strtok(NULL, " \n")) argv[argc++] = tok;
  argv[argc] = NULL;
  pid_t pid = fork();
  if (pid == 0) {
    setenv("HOME", "/tmp", 1);
    setenv("CAPSTEP_VCAN", "vcan0", 1);
    execv("/test", argv);
    perror("vcan_init: exec /test");
    _exit(126);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) finish(122);
  finish(WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0));
  return 0;
}
