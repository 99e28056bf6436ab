#pragma once
/// zstd compression of MCAP chunks (Debian's libzstd). The compressor keeps its context and output
/// buffer between chunks, so a long run allocates them once. Logger thread and tools.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace capstep::telemetry {

class ZstdCompressor {
 public:
  /// `level`: zstd's 1 (fastest) .. 19; 3 is zstd's default.
  explicit ZstdCompressor(int level);
  ~ZstdCompressor();
  ZstdCompressor(const ZstdCompressor&) = delete;
  ZstdCompressor& operator=(const ZstdCompressor&) = delete;

  /// One zstd frame holding `in`; valid until the next call. Throws std::runtime_error on a
  /// compressor failure.
  std::string_view compress(std::string_view in);

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
  int level_;
  std::string out_;
};

/// Decompresses one chunk's frame that must expand to exactly `size` bytes; throws
/// std::runtime_error naming `what` otherwise.
std::string zstd_decompress(std::string_view in, std::uint64_t size, const std::string& what);

}  // namespace capstep::telemetry
