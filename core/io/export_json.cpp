#include "core/io/export_json.hpp"

#include <charconv>
#include <cstdio>

namespace sd {

namespace {

class Parser {
 public:
  explicit Parser(std::string_view t) : t_(t) {}

  bool document(JsonValue& out, std::string& error) {
    if (!value(out, 0)) {
      error = "byte " + std::to_string(pos_) + ": " + why_;
      return false;
    }
    skip();
    if (pos_ != t_.size()) {
      error = "byte " + std::to_string(pos_) + ": unexpected text after the JSON value";
      return false;
    }
    return true;
  }

 private:
  bool fail(const char* why) {
    why_ = why;
    return false;
  }
  void skip() {
    while (pos_ < t_.size() && (t_[pos_] == ' ' || t_[pos_] == '\n' || t_[pos_] == '\r' || t_[pos_] == '\t')) ++pos_;
  }
  bool literal(std::string_view word) {
    if (t_.substr(pos_, word.size()) != word) return fail("invalid literal");
    pos_ += word.size();
    return true;
  }
  bool value(JsonValue& v, int depth) {
    if (depth > 64) return fail("nested too deeply");
    skip();
    if (pos_ >= t_.size()) return fail("unexpected end of text");
    const char c = t_[pos_];
    if (c == '{') return object(v, depth);
    if (c == '[') return array(v, depth);
    if (c == '"') {
      v.type = JsonValue::Type::String;
      return string(v.text);
    }
    if (c == 't') {
      v.type = JsonValue::Type::Bool;
      v.boolean = true;
      return literal("true");
    }
    if (c == 'f') {
      v.type = JsonValue::Type::Bool;
      return literal("false");
    }
    if (c == 'n') return literal("null");
    v.type = JsonValue::Type::Number;
    const auto r = std::from_chars(t_.data() + pos_, t_.data() + t_.size(), v.number);
    if (r.ec != std::errc()) return fail("expected a value");
    pos_ = static_cast<std::size_t>(r.ptr - t_.data());
    return true;
  }
  bool object(JsonValue& v, int depth) {
    v.type = JsonValue::Type::Object;
    ++pos_;
    skip();
    if (pos_ < t_.size() && t_[pos_] == '}') return ++pos_, true;
    while (true) {
      skip();
      std::string key;
      if (pos_ >= t_.size() || t_[pos_] != '"') return fail("expected a member name");
      if (!string(key)) return false;
      skip();
      if (pos_ >= t_.size() || t_[pos_] != ':') return fail("expected ':'");
      ++pos_;
      JsonValue member;
      if (!value(member, depth + 1)) return false;
      v.members.push_back({std::move(key), std::move(member)});
      skip();
      if (pos_ < t_.size() && t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < t_.size() && t_[pos_] == '}') return ++pos_, true;
      return fail("expected ',' or '}'");
    }
  }
  bool array(JsonValue& v, int depth) {
    v.type = JsonValue::Type::Array;
    ++pos_;
    skip();
    if (pos_ < t_.size() && t_[pos_] == ']') return ++pos_, true;
    while (true) {
      JsonValue item;
      if (!value(item, depth + 1)) return false;
      v.items.push_back(std::move(item));
      skip();
      if (pos_ < t_.size() && t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < t_.size() && t_[pos_] == ']') return ++pos_, true;
      return fail("expected ',' or ']'");
    }
  }
  static void utf8(unsigned cp, std::string& out) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }
  bool string(std::string& out) {
    ++pos_;  // opening quote
    while (pos_ < t_.size()) {
      const char c = t_[pos_++];
      if (c == '"') return true;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= t_.size()) break;
      const char e = t_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = 0;
          if (pos_ + 4 > t_.size()) return fail("short \\u escape");
          const auto r = std::from_chars(t_.data() + pos_, t_.data() + pos_ + 4, cp, 16);
          if (r.ptr != t_.data() + pos_ + 4) return fail("bad \\u escape");
          pos_ += 4;
          utf8(cp, out);  // surrogate pairs are kept as two code points (labels are plain text)
          break;
        }
        default: return fail("bad escape in string");
      }
    }
    return fail("unterminated string");
  }

  std::string_view t_;
  std::size_t pos_ = 0;
  const char* why_ = "";
};

std::string numberText(double v) {
  if (!(v - v == 0.0)) return "null";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string jsonQuote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

const JsonValue* JsonValue::find(const std::string& key) const {
  for (const auto& [k, v] : members) {
    if (k == key) return &v;
  }
  return nullptr;
}

double JsonValue::numberOr(const std::string& key, double fallback) const {
  const JsonValue* v = find(key);
  return v && v->type == Type::Number ? v->number : fallback;
}

std::string JsonValue::stringOr(const std::string& key, const std::string& fallback) const {
  const JsonValue* v = find(key);
  return v && v->type == Type::String ? v->text : fallback;
}

bool parseJson(std::string_view text, JsonValue& out, std::string& error) {
  out = JsonValue{};
  return Parser(text).document(out, error);
}

std::string jsonToText(const JsonValue& v) {
  switch (v.type) {
    case JsonValue::Type::Null: return "null";
    case JsonValue::Type::Bool: return v.boolean ? "true" : "false";
    case JsonValue::Type::Number: return numberText(v.number);
    case JsonValue::Type::String: return jsonQuote(v.text);
    case JsonValue::Type::Array: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.items.size(); ++i) s += (i ? "," : "") + jsonToText(v.items[i]);
      return s + "]";
    }
    case JsonValue::Type::Object: {
      std::string s = "{";
      for (std::size_t i = 0; i < v.members.size(); ++i) {
        s += (i ? "," : "") + jsonQuote(v.members[i].first) + ":" + jsonToText(v.members[i].second);
      }
      return s + "}";
    }
  }
  return "null";
}

void flattenJson(const JsonValue& v, const std::string& prefix, std::vector<std::string>& lines) {
  if (v.type == JsonValue::Type::Object && !v.members.empty()) {
    for (const auto& [k, m] : v.members) flattenJson(m, prefix.empty() ? k : prefix + "." + k, lines);
    return;
  }
  if (v.type == JsonValue::Type::Array) {
    bool scalars = true;
    for (const auto& i : v.items) scalars = scalars && i.type != JsonValue::Type::Array && i.type != JsonValue::Type::Object;
    if (!scalars) {
      for (std::size_t i = 0; i < v.items.size(); ++i) flattenJson(v.items[i], prefix + "[" + std::to_string(i) + "]", lines);
      return;
    }
  }
  lines.push_back(prefix + " = " + (v.type == JsonValue::Type::String ? v.text : jsonToText(v)));
}

}  // namespace sd
