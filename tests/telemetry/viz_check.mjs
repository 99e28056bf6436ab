// A Foxglove WebSocket client against `capstep run --viz`: @foxglove/ws-protocol's FoxgloveClient
// (over the `ws` package) checks the advertised channels, the rates of /joint_states and /tf,
// the transforms against the URDF, and the parameters (one accepted change, seen on /events, one
// refused);
// meanwhile a second client subscribes to every channel and stops reading for STALL_S seconds.
// Usage: node viz_check.mjs URL STALL_S
import foxglove from "@foxglove/ws-protocol";  // CommonJS: its exports through the default
import WebSocket from "ws";
import net from "node:net";

const { FoxgloveClient } = foxglove;

const [url, stallArg] = process.argv.slice(2);
const stallS = Number(stallArg);
const failures = [];
const expect = (ok, what) => {
  if (!ok) failures.push(what);
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const text = new TextDecoder();

// The stalled client: a raw socket that does the handshake, subscribes to every channel, then
// reads nothing for stallS seconds (the kernel's buffers fill, then the server's queue).
function stalledClient(channelIds) {
  return new Promise((resolve, reject) => {
    const { hostname, port } = new URL(url);
    const sock = net.connect(Number(port), hostname);
    let reply = "";
    sock.on("error", reject);
    sock.on("connect", () =>
      sock.write(
        "GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n" +
          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
          "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n",
      ),
    );
    const onData = (d) => {
      reply += d.toString("latin1");
      if (!reply.includes("\r\n\r\n")) return;
      sock.off("data", onData);
      if (!reply.startsWith("HTTP/1.1 101")) return reject(new Error("handshake: " + reply));
      const body = Buffer.from(
        JSON.stringify({
          op: "subscribe",
          subscriptions: channelIds.map((id) => ({ id: 1000 + id, channelId: id })),
        }),
      );
      const mask = Buffer.from([1, 2, 3, 4]);
      const head = body.length < 126 ? Buffer.from([0x81, 0x80 | body.length])
                                      : Buffer.from([0x81, 0x80 | 126, body.length >> 8, body.length & 255]);
      sock.write(Buffer.concat([head, mask, body.map((b, i) => b ^ mask[i % 4])]));
      sock.pause();  // stop reading
      setTimeout(() => {
        sock.destroy();
        resolve();
      }, stallS * 1000);
    };
    sock.on("data", onData);
  });
}

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const channels = new Map();  // topic -> channel
const subs = new Map();      // subscription id -> topic
const arrivals = new Map();  // topic -> arrival times (ms)
const last = new Map();      // topic -> last message
const replies = new Map();   // parameterValues by id
const statuses = [];
const events = [];           // /events messages
let stalled;
client.on("serverInfo", (info) => {
  expect(info.capabilities.includes("parameters") && info.capabilities.includes("parametersSubscribe"),
         "serverInfo lists the parameters capabilities");
  expect((info.supportedEncodings ?? []).includes("json"), "serverInfo lists the json encoding");
});
client.on("advertise", (list) => {
  for (const c of list) channels.set(c.topic, c);
  for (const topic of ["/joint_states", "/tf", "/robot_description", "/cycle", "/events"]) {
    const c = channels.get(topic);
    expect(c !== undefined, `${topic} advertised`);
    if (c) subs.set(client.subscribe(c.id), topic);
  }
  for (const c of list) {
    expect(c.encoding === "json" && c.schemaEncoding === "jsonschema", `${c.topic}: json + jsonschema`);
    JSON.parse(c.schema);
  }
  stalled = stalledClient(list.map((c) => c.id));
});
client.on("message", ({ subscriptionId, data }) => {
  const topic = subs.get(subscriptionId);
  if (!arrivals.has(topic)) arrivals.set(topic, []);
  arrivals.get(topic).push(performance.now());
  const m = JSON.parse(text.decode(data));
  last.set(topic, m);
  if (topic === "/events") events.push(m);
});
const updates = [];          // parameterValues without an id: subscribed changes
client.on("parameterValues", (p) => (p.id === undefined ? updates.push(...p.parameters)
                                                        : replies.set(p.id, p.parameters)));
client.on("status", (s) => statuses.push(s));
client.on("error", (e) => failures.push("client error: " + e));

const waitFor = async (what, ok, ms = 3000) => {
  for (const t0 = performance.now(); performance.now() - t0 < ms; await sleep(20)) if (ok()) return true;
  failures.push("timed out waiting for " + what);
  return false;
};

await waitFor("the first /tf", () => arrivals.has("/tf"), 5000);
await sleep(500);
const window = [performance.now(), performance.now() + 3000];
await sleep(3100);
const rate = (topic) =>
  ((arrivals.get(topic) ?? []).filter((t) => t >= window[0] && t < window[1]).length * 1000) /
  (window[1] - window[0]);
const rates = { "/joint_states": rate("/joint_states"), "/tf": rate("/tf"), "/cycle": rate("/cycle") };
console.log("rates over 3 s (Hz):", JSON.stringify(rates));
expect(Math.abs(rates["/joint_states"] - 100) <= 15, `/joint_states at 100 Hz +-15 %: ${rates["/joint_states"]}`);
expect(Math.abs(rates["/tf"] - 50) <= 7.5, `/tf at 50 Hz +-15 %: ${rates["/tf"]}`);

const urdf = last.get("/robot_description")?.data ?? "";
const links = (urdf.match(/<link[\s>]/g) ?? []).length;
const tf = last.get("/tf")?.transforms ?? [];
console.log(`/tf: ${tf.length} transforms, URDF ${links} links`);
expect(links > 0 && tf.length === links, "/tf has one transform per link (world -> root + one per parent)");
expect(tf.length > 0 && tf[0].parent_frame_id === "world", "/tf starts at world");
const names = new Set(tf.map((t) => t.child_frame_id));
expect(names.size === tf.length, "each link once in /tf");
const js = last.get("/joint_states");
expect(js && js.name.length === js.position_rad.length && js.name.length > 0, "/joint_states names and positions");

// Parameters: one accepted change (visible in the run's log afterwards), one refused.
const key = "controller.open_loop_step_time";
client.getParameters([key, "/robot_description"], "get");
await waitFor("getParameters reply", () => replies.has("get"));
const before = replies.get("get")?.find((p) => p.name === key)?.value;
expect(typeof before === "number", `${key} is a number parameter: ${before}`);
expect(replies.get("get")?.find((p) => p.name === "/robot_description")?.value === urdf,
       "the /robot_description parameter is the URDF of the topic");
client.subscribeParameterUpdates([key]);
client.setParameters([{ name: key, value: 0.5 }], "set-ok");
await waitFor("setParameters reply", () => replies.has("set-ok"));
expect(replies.get("set-ok")?.find((p) => p.name === key)?.value === 0.5, `${key} set to 0.5`);
await waitFor("the change's /events message on the stream", () =>
  events.some((e) => e.kind === "parameter" && e.detail.startsWith(`${key} = 0.5 (was `)));
await waitFor("the subscribed parameter's update", () =>
  updates.some((p) => p.name === key && p.value === 0.5));
client.setParameters([{ name: key, value: 99 }], "set-bad");
await waitFor("refused setParameters reply", () => replies.has("set-bad"));
const refusal = statuses.find((s) => s.id === "set-bad");
console.log("refusal:", refusal?.message);
expect(refusal?.level === 2 && /rejected/.test(refusal.message), "99 refused with the loader's message");
expect(replies.get("set-bad")?.find((p) => p.name === key)?.value === 0.5, "a refused value changes nothing");
console.log(`parameter ${key}: ${before} -> 0.5, 99 refused`);
client.close();
await stalled;
if (failures.length > 0) {
  for (const f of failures) console.error("FAIL: " + f);
  process.exit(1);
}
console.log("ok: the live stream read by @foxglove/ws-protocol");
