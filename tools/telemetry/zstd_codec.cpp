#include "tools/telemetry/zstd_codec.hpp"

#include <zstd.h>

#include <stdexcept>

namespace capstep::telemetry {

struct ZstdCompressor::Context {
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ~Context() { ZSTD_freeCCtx(cctx); }
};

ZstdCompressor::ZstdCompressor(int level) : ctx_(std::make_unique<Context>()), level_(level) {
  if (ctx_->cctx == nullptr) throw std::runtime_error("zstd: cannot create a compression context");
}

ZstdCompressor::~ZstdCompressor() = default;

std::string_view ZstdCompressor::compress(std::string_view in) {
  const std::size_t bound = ZSTD_compressBound(in.size());
  if (out_.size() < bound) out_.resize(bound);
  const std::size_t n =
      ZSTD_compressCCtx(ctx_->cctx, out_.data(), out_.size(), in.data(), in.size(), level_);
  if (ZSTD_isError(n) != 0)
    throw std::runtime_error(std::string("zstd: compression failed: ") + ZSTD_getErrorName(n));
  return std::string_view(out_.data(), n);
}

std::string zstd_decompress(std::string_view in, std::uint64_t size, const std::string& what) {
  std::string out(size, '\0');
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
  if (ZSTD_isError(n) != 0) throw std::runtime_error(what + ": zstd: " + ZSTD_getErrorName(n));
  if (n != size)
    throw std::runtime_error(what + ": decompressed to " + std::to_string(n) +
                             " bytes, the chunk says " + std::to_string(size));
  return out;
}

}  // namespace capstep::telemetry
