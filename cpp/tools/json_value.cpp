#include "json_value.hpp"

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"
#include "treevo/spec_reader.hpp"

namespace treevo::eval {

namespace {

using Json = nlohmann::json;

// nlohmann's message without its "[json.exception.parse_error.101] " tag:
// "parse error at line 3, column 5: syntax error while parsing ...".
std::string untagged(const std::exception& e) {
  const std::string what = e.what();
  const auto tag_end = what.find("] ");
  return tag_end == std::string::npos ? what : what.substr(tag_end + 2);
}

// Builds the Value on an explicit stack of open objects and arrays.
class SpecBuilder {
 public:
  bool null() { return put(Value()); }
  bool boolean(bool b) { return put(Value(b)); }
  bool number_integer(Json::number_integer_t i) { return put(Value(static_cast<std::int64_t>(i))); }
  bool number_unsigned(Json::number_unsigned_t u) {
    // Python reads such a number as an int too large for int64 and hands it
    // over as a double; do the same so both readers see one spec.
    if (u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      return put(Value(static_cast<std::int64_t>(u)));
    return put(Value(static_cast<double>(u)));
  }
  bool number_float(Json::number_float_t d, const std::string&) { return put(Value(d)); }
  bool string(std::string& s) { return put(Value(std::move(s))); }
  bool binary(Json::binary_t&) { return false; }  // the text parser never produces these
  bool start_object(std::size_t) { return open(true); }
  bool key(std::string& k) {
    stack_.back().key = std::move(k);
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(false); }
  bool end_array() { return close(); }

  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& e) {
    // 406: a number beyond a double ("1e400", a 5,000-digit integer), where
    // Python's reader sees an infinity.
    if (e.id == 406)
      throw SpecError(path(), "expected a finite number, got " + excerpt(token) + " (beyond a double's range)");
    throw JsonSyntaxError(untagged(e));
  }

  Value result() { return std::move(*root_); }

 private:
  struct Frame {
    bool is_object;
    Value::Object object;
    Value::Array array;
    std::string key;  // of the member being read
  };

  bool open(bool is_object) {
    // check_json_text has bounded the nesting already; this keeps the
    // builder safe on its own.
    if (static_cast<int>(stack_.size()) >= kMaxNesting)
      throw SpecError(path(1), std::string(nesting_problem()));
    stack_.push_back(Frame{is_object, {}, {}, {}});
    return true;
  }

  bool close() {
    Frame frame = std::move(stack_.back());
    stack_.pop_back();
    return put(frame.is_object ? Value(std::move(frame.object)) : Value(std::move(frame.array)));
  }

  bool put(Value v) {
    if (stack_.empty()) {
      root_ = std::move(v);
    } else if (Frame& f = stack_.back(); f.is_object) {
      f.object.emplace_back(std::move(f.key), std::move(v));
    } else {
      f.array.push_back(std::move(v));
    }
    return true;
  }

  // The path of the value being read ("tree.left.weights[3]"), or of its
  // first `segments` levels.
  std::string path(std::size_t segments = std::string::npos) const {
    std::string out;
    for (std::size_t k = 0; k < stack_.size() && k < segments; ++k)
      out = stack_[k].is_object ? join_path(out, excerpt(stack_[k].key)) : join_path(out, stack_[k].array.size());
    return out;
  }

  std::vector<Frame> stack_;
  std::optional<Value> root_;
};

}  // namespace

Value parse_json(std::string_view text) {
  SpecBuilder builder;
  if (!Json::sax_parse(text.begin(), text.end(), &builder)) throw JsonSyntaxError("unsupported JSON value");
  return builder.result();
}

}  // namespace treevo::eval
