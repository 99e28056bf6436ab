#pragma once
/// A small JSON text builder for telemetry messages: one reused buffer, numbers through
/// std::to_chars (floats in their shortest round-trip form, so a float field costs ~8 bytes), no
/// DOM. Non-finite numbers are written as null (JSON has no NaN). Logger thread, not the loop.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>

namespace capstep::telemetry {

class JsonWriter {
 public:
  void clear() noexcept {
    out_.clear();
    comma_ = false;
  }
  std::string_view view() const noexcept { return out_; }

  JsonWriter& begin_object() { return open('{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array() { return open('['); }
  JsonWriter& end_array() { return close(']'); }
  /// An object key (plain ASCII names only: no escaping).
  JsonWriter& key(std::string_view k) {
    sep();
    out_ += '"';
    out_ += k;
    out_ += "\":";
    comma_ = false;
    return *this;
  }
  JsonWriter& value(float v) { return number(v); }
  JsonWriter& value(double v) { return number(v); }
  /// A double with a fixed number of decimals (times: "12.345678" rather than 17 digits).
  JsonWriter& fixed(double v, int decimals) {
    sep();
    if (!std::isfinite(v)) return raw("null");
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    if (r.ec != std::errc()) {  // too large for fixed notation (a diverged estimate): exponent
      comma_ = false;
      return number(v);
    }
    out_.append(buf, static_cast<std::size_t>(r.ptr - buf));
    comma_ = true;
    return *this;
  }
  JsonWriter& fixed(float v, int decimals) { return fixed(static_cast<double>(v), decimals); }
  JsonWriter& value(std::int64_t v) { return integer(v); }
  JsonWriter& value(std::uint64_t v) { return integer(v); }
  JsonWriter& value(int v) { return integer(v); }
  JsonWriter& value(unsigned v) { return integer(v); }
  JsonWriter& value(bool v) {
    sep();
    return raw(v ? "true" : "false");
  }
  /// A string value, with the escapes JSON requires.
  JsonWriter& value(std::string_view s) {
    sep();
    out_ += '"';
    for (const char ch : s) {
      if (ch == '"' || ch == '\\') {
        out_ += '\\';
        out_ += ch;
      } else if (static_cast<unsigned char>(ch) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(ch));
        out_ += buf;
      } else {
        out_ += ch;
      }
    }
    out_ += '"';
    comma_ = true;
    return *this;
  }
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  /// key + value in one call.
  template <typename T>
  JsonWriter& field(std::string_view k, T v) {
    key(k);
    return value(v);
  }

 private:
  void sep() {
    if (comma_) out_ += ',';
  }
  JsonWriter& raw(std::string_view s) {
    out_ += s;
    comma_ = true;
    return *this;
  }
  JsonWriter& open(char c) {
    sep();
    out_ += c;
    comma_ = false;
    return *this;
  }
  JsonWriter& close(char c) {
    out_ += c;
    comma_ = true;
    return *this;
  }
  template <typename F>
  JsonWriter& number(F v) {
    sep();
    if (!std::isfinite(v)) return raw("null");
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, static_cast<std::size_t>(r.ptr - buf));
    comma_ = true;
    return *this;
  }
  template <typename I>
  JsonWriter& integer(I v) {
    sep();
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, static_cast<std::size_t>(r.ptr - buf));
    comma_ = true;
    return *this;
  }

  std::string out_;
  bool comma_ = false;
};

}  // namespace capstep::telemetry
