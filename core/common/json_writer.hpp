// A small streaming JSON writer for reports and tool output (no DOM, no dependency).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace pronk {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}

  JsonWriter& beginObject() { return open('{'); }
  JsonWriter& endObject() { return close('}'); }
  JsonWriter& beginArray() { return open('['); }
  JsonWriter& endArray() { return close(']'); }

  JsonWriter& key(std::string_view k) {
    separate();
    string(k);
    out_ << ':';
    after_key_ = true;
    return *this;
  }

  JsonWriter& value(double v) {
    separate();
    if (!std::isfinite(v)) {
      out_ << "null";  // JSON has no NaN or Inf
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      out_ << buf;
    }
    return *this;
  }
  JsonWriter& value(int v) {
    separate();
    out_ << v;
    return *this;
  }
  JsonWriter& value(bool v) {
    separate();
    out_ << (v ? "true" : "false");
    return *this;
  }
  JsonWriter& value(std::string_view v) {
    separate();
    string(v);
    return *this;
  }
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }

  // A vector as an array; a matrix as an array of rows.
  template <typename Derived>
  JsonWriter& value(const Eigen::MatrixBase<Derived>& m) {
    const bool vector = m.cols() == 1;
    if (!vector) beginArray();
    for (Eigen::Index r = 0; r < (vector ? 1 : m.rows()); ++r) {
      beginArray();
      const Eigen::Index n = vector ? m.rows() : m.cols();
      for (Eigen::Index i = 0; i < n; ++i) value(static_cast<double>(vector ? m(i, 0) : m(r, i)));
      endArray();
    }
    if (!vector) endArray();
    return *this;
  }
  JsonWriter& value(const std::vector<std::string>& v) {
    beginArray();
    for (const auto& s : v) value(std::string_view(s));
    return endArray();
  }

  template <typename T>
  JsonWriter& field(std::string_view k, const T& v) {
    key(k);
    return value(v);
  }

 private:
  JsonWriter& open(char c) {
    separate();
    out_ << c;
    first_ = true;
    return *this;
  }
  JsonWriter& close(char c) {
    out_ << c;
    first_ = false;
    return *this;
  }
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_) out_ << ',';
    first_ = false;
  }
  void string(std::string_view s) {
    out_ << '"';
    for (char c : s) {
      switch (c) {
        case '"':
          out_ << "\\\"";
          break;
        case '\\':
          out_ << "\\\\";
          break;
        case '\n':
          out_ << "\\n";
          break;
        case '\t':
          out_ << "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out_ << buf;
          } else {
            out_ << c;
          }
      }
    }
    out_ << '"';
  }

  std::ostream& out_;
  bool first_ = true;
  bool after_key_ = false;
};

}  // namespace pronk
