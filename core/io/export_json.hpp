#pragma once
// A small JSON reader for run.json (RFC 8259 values; numbers as double), so an export can list the
// run's metadata and annotations without knowing every section other stages write.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sd {

struct JsonMember;

struct JsonValue {
  enum class Type { Null, Bool, Number, String, Array, Object };
  Type type = Type::Null;
  bool boolean = false;
  double number = 0.0;
  std::string text;                                      // String
  std::vector<JsonValue> items;                          // Array
  // Object, in file order. Not std::pair: a pair of the still incomplete JsonValue does not compile
  // with libstdc++ 12 under clang 14 (the fuzz preset); a vector of an incomplete struct is standard.
  std::vector<JsonMember> members;

  // Member `key` of an object, or nullptr.
  const JsonValue* find(const std::string& key) const;
  // The number of member `key` (when it is one) or `fallback`.
  double numberOr(const std::string& key, double fallback) const;
  std::string stringOr(const std::string& key, const std::string& fallback) const;
};

// One object member; `first`/`second` as the std::pair it replaces.
struct JsonMember {
  std::string first;
  JsonValue second;
};

// Parses `text` into `out`; false with `error` giving the byte offset and the reason.
bool parseJson(std::string_view text, JsonValue& out, std::string& error);

// `s` as a JSON string literal: quotes, backslash and control characters escaped (\n \r \t short,
// the others \u00XX); other bytes (UTF-8) as they are.
std::string jsonQuote(const std::string& s);

// Compact one-line form of a value (numbers shortest round trip).
std::string jsonToText(const JsonValue& v);

// "a.b.c = value" lines for every scalar (arrays of scalars in one line), in file order.
void flattenJson(const JsonValue& v, const std::string& prefix, std::vector<std::string>& lines);

}  // namespace sd
