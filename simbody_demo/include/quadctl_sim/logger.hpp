#pragma once
// CSV log (one row per logged control tick) and a flat JSON metrics file.
#include <charconv>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace quadctl_sim {

/// Columns are declared once (names), then rows are filled by index.
class CsvLogger {
 public:
  int addColumn(const std::string& name) {
    if (file_) throw std::logic_error("CsvLogger: columns after open()");
    names_.push_back(name);
    return static_cast<int>(names_.size()) - 1;
  }
  int columns() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }

  void open(const std::string& path) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot write " + path);
    for (size_t i = 0; i < names_.size(); ++i) std::fprintf(file_, "%s%s", i ? "," : "", names_[i].c_str());
    std::fputc('\n', file_);
    row_.assign(names_.size(), 0.0);
  }
  bool isOpen() const { return file_ != nullptr; }
  double& operator[](int i) { return row_[i]; }
  void set(int i, double x) { row_[i] = x; }
  /// One row, 7 significant digits (std::to_chars: several times faster than printf).
  void writeRow() {
    if (!file_) return;
    buf_.resize(row_.size() * 24 + 2);
    char* p = buf_.data();
    char* const end = buf_.data() + buf_.size();
    for (size_t i = 0; i < row_.size(); ++i) {
      if (i) *p++ = ',';
      const double x = row_[i];
      if (!std::isfinite(x)) {
        std::memcpy(p, "nan", 3);
        p += 3;
      } else if (x == std::floor(x) && std::abs(x) < 1e9) {
        p = std::to_chars(p, end, static_cast<long long>(x)).ptr;
      } else {
        p = std::to_chars(p, end, x, std::chars_format::general, 7).ptr;
      }
    }
    *p++ = '\n';
    std::fwrite(buf_.data(), 1, static_cast<size_t>(p - buf_.data()), file_);
  }
  void close() {
    if (file_) std::fclose(file_);
    file_ = nullptr;
  }
  ~CsvLogger() { close(); }

 private:
  std::vector<std::string> names_;
  std::vector<double> row_;
  std::vector<char> buf_;
  std::FILE* file_ = nullptr;
};

/// Ordered flat JSON object of numbers, booleans, strings and string lists.
class JsonWriter {
 public:
  void num(const std::string& k, double v) {
    char b[64];
    if (std::isfinite(v)) std::snprintf(b, sizeof b, "%.6g", v);
    else std::snprintf(b, sizeof b, "null");
    add(k, b);
  }
  void integer(const std::string& k, long v) { add(k, std::to_string(v)); }
  void boolean(const std::string& k, bool v) { add(k, v ? "true" : "false"); }
  void str(const std::string& k, const std::string& v) { add(k, quote(v)); }
  void strList(const std::string& k, const std::vector<std::string>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
    add(k, s + "]");
  }
  void numList(const std::string& k, const std::vector<double>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) {
      char b[64];
      std::snprintf(b, sizeof b, "%.6g", v[i]);
      s += (i ? ", " : "") + std::string(std::isfinite(v[i]) ? b : "null");
    }
    add(k, s + "]");
  }
  std::string text() const {
    std::string s = "{\n";
    for (size_t i = 0; i < kv_.size(); ++i)
      s += "  " + quote(kv_[i].first) + ": " + kv_[i].second + (i + 1 < kv_.size() ? ",\n" : "\n");
    return s + "}\n";
  }
  void save(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + path);
    const std::string t = text();
    std::fwrite(t.data(), 1, t.size(), f);
    std::fclose(f);
  }

 private:
  static std::string quote(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      o += c;
    }
    return o + "\"";
  }
  void add(const std::string& k, const std::string& v) { kv_.emplace_back(k, v); }
  std::vector<std::pair<std::string, std::string>> kv_;
};

}  // namespace quadctl_sim
