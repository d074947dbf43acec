#include "loadcomp/drivers/rsi_protocol.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

namespace loadcomp::drivers::rsi {
namespace {

constexpr int kMaxDepth = 8;
constexpr std::size_t kMaxAttributes = 128;

struct Attribute {
  std::string_view name, value;
};

/// One element of a document: its name, depth (root 0), attributes and the text before its
/// first child (trimmed).
struct Element {
  std::string_view name;
  std::string_view text;
  std::uint16_t first_attribute = 0;
  std::uint8_t attribute_count = 0;
  std::uint8_t depth = 0;
};

/// A parsed document: views into the input text, fixed capacity.
struct Document {
  std::array<Element, kMaxElements> elements;
  std::size_t element_count = 0;
  std::array<Attribute, kMaxAttributes> attributes;
  std::size_t attribute_count = 0;

  std::string_view attribute(const Element& e, std::string_view name) const noexcept {
    for (std::size_t i = 0; i < e.attribute_count; ++i) {
      const Attribute& a = attributes[e.first_attribute + i];
      if (a.name == name) return a.value;
    }
    return {};
  }
  bool has_attribute(const Element& e, std::string_view name) const noexcept {
    for (std::size_t i = 0; i < e.attribute_count; ++i)
      if (attributes[e.first_attribute + i].name == name) return true;
    return false;
  }
};

bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool is_name_start(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':';
}
bool is_name_char(char c) noexcept {
  return is_name_start(c) || (c >= '0' && c <= '9') || c == '.' || c == '-';
}

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// A small well-formedness parser: declaration, comments, elements, attributes, text. No
/// entities, CDATA or DOCTYPE (RSI uses none).
class Parser {
 public:
  Parser(std::string_view xml, Document& doc) : s_(xml), doc_(doc) {}

  ParseError run() noexcept {
    doc_.element_count = 0;
    doc_.attribute_count = 0;
    // Trailing NUL bytes (C senders) are padding.
    while (!s_.empty() && s_.back() == '\0') s_.remove_suffix(1);
    skip_misc();
    if (starts_with("<?")) {
      const std::size_t end = s_.find("?>", i_);
      if (end == std::string_view::npos) return ParseError::kSyntax;
      i_ = end + 2;
    }
    skip_misc();
    if (i_ >= s_.size() || s_[i_] != '<') return ParseError::kSyntax;
    const ParseError e = element(0);
    if (e != ParseError::kNone) return e;
    skip_misc();
    if (error_ != ParseError::kNone) return error_;
    return i_ == s_.size() ? ParseError::kNone : ParseError::kSyntax;
  }

 private:
  bool starts_with(std::string_view p) const noexcept { return s_.substr(i_, p.size()) == p; }

  void skip_space() noexcept {
    while (i_ < s_.size() && is_space(s_[i_])) ++i_;
  }

  /// Whitespace and comments.
  void skip_misc() noexcept {
    for (;;) {
      skip_space();
      if (!starts_with("<!--")) return;
      const std::size_t end = s_.find("-->", i_ + 4);
      if (end == std::string_view::npos) {
        error_ = ParseError::kSyntax;
        i_ = s_.size();
        return;
      }
      i_ = end + 3;
    }
  }

  bool name(std::string_view& out) noexcept {
    const std::size_t start = i_;
    if (i_ >= s_.size() || !is_name_start(s_[i_])) return false;
    while (i_ < s_.size() && is_name_char(s_[i_])) ++i_;
    out = s_.substr(start, i_ - start);
    return true;
  }

  /// Parses the element at i_ ('<'), its attributes and content.
  ParseError element(int depth) noexcept {
    if (depth >= kMaxDepth || doc_.element_count >= kMaxElements)
      return ParseError::kTooManyElements;
    Element& e = doc_.elements[doc_.element_count++];
    e = Element{};
    e.depth = static_cast<std::uint8_t>(depth);
    ++i_;  // '<'
    if (!name(e.name)) return ParseError::kSyntax;
    e.first_attribute = static_cast<std::uint16_t>(doc_.attribute_count);
    for (;;) {
      const std::size_t before = i_;
      skip_space();
      if (i_ >= s_.size()) return ParseError::kSyntax;
      if (starts_with("/>")) {
        i_ += 2;
        return ParseError::kNone;
      }
      if (s_[i_] == '>') {
        ++i_;
        break;
      }
      if (i_ == before) return ParseError::kSyntax;  // attributes are separated by space
      Attribute a;
      if (!name(a.name)) return ParseError::kSyntax;
      skip_space();
      if (i_ >= s_.size() || s_[i_] != '=') return ParseError::kSyntax;
      ++i_;
      skip_space();
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) return ParseError::kSyntax;
      const char quote = s_[i_++];
      const std::size_t end = s_.find(quote, i_);
      if (end == std::string_view::npos) return ParseError::kSyntax;
      a.value = s_.substr(i_, end - i_);
      if (a.value.find_first_of("<&") != std::string_view::npos) return ParseError::kSyntax;
      i_ = end + 1;
      for (std::size_t k = 0; k < e.attribute_count; ++k)
        if (doc_.attributes[e.first_attribute + k].name == a.name) return ParseError::kSyntax;
      if (doc_.attribute_count >= kMaxAttributes) return ParseError::kTooManyElements;
      doc_.attributes[doc_.attribute_count++] = a;
      ++e.attribute_count;
    }
    // Content: text, comments and children, up to the matching end tag.
    bool have_text = false;
    for (;;) {
      const std::size_t text_start = i_;
      const std::size_t lt = s_.find('<', i_);
      if (lt == std::string_view::npos) return ParseError::kSyntax;
      const std::string_view text = s_.substr(text_start, lt - text_start);
      if (text.find('&') != std::string_view::npos) return ParseError::kSyntax;
      if (!have_text && !trim(text).empty()) {
        e.text = trim(text);
        have_text = true;
      }
      i_ = lt;
      if (starts_with("<!--")) {
        const std::size_t end = s_.find("-->", i_ + 4);
        if (end == std::string_view::npos) return ParseError::kSyntax;
        i_ = end + 3;
        continue;
      }
      if (starts_with("</")) {
        i_ += 2;
        std::string_view closing;
        if (!name(closing) || closing != e.name) return ParseError::kSyntax;
        skip_space();
        if (i_ >= s_.size() || s_[i_] != '>') return ParseError::kSyntax;
        ++i_;
        return ParseError::kNone;
      }
      if (starts_with("<!") || starts_with("<?")) return ParseError::kSyntax;
      have_text = true;  // text after a child is not the element's text
      const ParseError child = element(depth + 1);
      if (child != ParseError::kNone) return child;
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
  Document& doc_;
  ParseError error_ = ParseError::kNone;
};

/// A finite double; an optional leading '+' and surrounding blanks are accepted.
bool parse_number(std::string_view text, double& value) noexcept {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

bool parse_integer(std::string_view text, std::int64_t& value) noexcept {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

ParseError parse_ipoc(std::string_view text, Ipoc& ipoc) noexcept {
  text = trim(text);
  if (text.empty() || text.size() > kMaxIpocDigits) return ParseError::kBadIpoc;
  for (const char c : text)
    if (c < '0' || c > '9') return ParseError::kBadIpoc;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), ipoc.value);
  if (ec != std::errc() || end != text.data() + text.size()) return ParseError::kBadIpoc;
  std::memcpy(ipoc.digits.data(), text.data(), text.size());
  ipoc.length = static_cast<std::uint8_t>(text.size());
  return ParseError::kNone;
}

/// Reads the six attributes `names` of e into values.
template <std::size_t N>
ParseError read_attributes(const Document& doc, const Element& e,
                           const std::array<std::string_view, N>& names,
                           std::array<double, N>& values) noexcept {
  for (std::size_t k = 0; k < N; ++k) {
    if (!doc.has_attribute(e, names[k])) return ParseError::kMissingAttribute;
    if (!parse_number(doc.attribute(e, names[k]), values[k])) return ParseError::kBadNumber;
  }
  return ParseError::kNone;
}

constexpr std::array<std::string_view, 6> kCartesianNames = {"X", "Y", "Z", "A", "B", "C"};
constexpr std::array<std::string_view, 6> kAxisNames = {"A1", "A2", "A3", "A4", "A5", "A6"};

/// Splits "Element.Attribute" into its parts (attribute empty when there is no dot).
void split_tag(std::string_view tag, std::string_view& element, std::string_view& attribute) noexcept {
  const std::size_t dot = tag.find('.');
  element = tag.substr(0, dot);
  attribute = dot == std::string_view::npos ? std::string_view{} : tag.substr(dot + 1);
}

/// Appends text to [p, end); false when it does not fit.
bool put(char*& p, char* end, std::string_view text) noexcept {
  if (static_cast<std::size_t>(end - p) < text.size()) return false;
  if (!text.empty()) std::memcpy(p, text.data(), text.size());
  p += text.size();
  return true;
}

/// Appends x with `precision` decimals, "-0.00" written as "0.00".
bool put_fixed(char*& p, char* end, double x, int precision) noexcept {
  if (!std::isfinite(x)) return false;
  const auto [next, ec] = std::to_chars(p, end, x, std::chars_format::fixed, precision);
  if (ec != std::errc()) return false;
  if (*p == '-') {
    bool zero = true;
    for (const char* c = p + 1; c < next; ++c) zero = zero && (*c == '0' || *c == '.');
    if (zero) {
      std::memmove(p, p + 1, static_cast<std::size_t>(next - p - 1));
      p = next - 1;
      return true;
    }
  }
  p = next;
  return true;
}

bool put_integer(char*& p, char* end, std::int64_t x) noexcept {
  const auto [next, ec] = std::to_chars(p, end, x);
  if (ec != std::errc()) return false;
  p = next;
  return true;
}

bool put_attributes(char*& p, char* end, const std::array<std::string_view, 6>& names,
                    const std::array<double, 6>& values, int precision) noexcept {
  for (std::size_t k = 0; k < 6; ++k) {
    if (!put(p, end, " ") || !put(p, end, names[k]) || !put(p, end, "=\"") ||
        !put_fixed(p, end, values[k], precision) || !put(p, end, "\""))
      return false;
  }
  return true;
}

}  // namespace

Ipoc Ipoc::from_value(std::uint64_t value) noexcept {
  Ipoc ipoc;
  ipoc.value = value;
  const auto [end, ec] = std::to_chars(ipoc.digits.data(), ipoc.digits.data() + kMaxIpocDigits, value);
  ipoc.length = ec == std::errc() ? static_cast<std::uint8_t>(end - ipoc.digits.data()) : 0;
  return ipoc;
}

const char* to_string(ParseError error) noexcept {
  switch (error) {
    case ParseError::kNone: return "ok";
    case ParseError::kTooLong: return "datagram too long";
    case ParseError::kSyntax: return "not well-formed XML";
    case ParseError::kTooManyElements: return "too many elements or too deep";
    case ParseError::kWrongRoot: return "unexpected root element";
    case ParseError::kDuplicateElement: return "an element twice";
    case ParseError::kMissingAttribute: return "an element lacks an attribute";
    case ParseError::kBadNumber: return "a value is not a finite number";
    case ParseError::kMissingIpoc: return "no IPOC";
    case ParseError::kBadIpoc: return "IPOC is not an unsigned 64-bit integer";
  }
  return "unknown";
}

ParseError parse_robot_message(std::string_view xml, RobotMessage& out) noexcept {
  if (xml.size() > kMaxDatagramSize) return ParseError::kTooLong;
  Document doc;
  if (const ParseError e = Parser(xml, doc).run(); e != ParseError::kNone) return e;
  if (doc.elements[0].name != "Rob") return ParseError::kWrongRoot;
  out = RobotMessage{};
  bool has_ipoc = false;
  for (std::size_t i = 1; i < doc.element_count; ++i) {
    const Element& e = doc.elements[i];
    if (e.depth != 1) continue;
    ParseError error = ParseError::kNone;
    bool* seen = nullptr;
    if (e.name == "RIst") {
      seen = &out.has_rist;
      if (!*seen) error = read_attributes(doc, e, kCartesianNames, out.rist);
    } else if (e.name == "RSol") {
      seen = &out.has_rsol;
      if (!*seen) error = read_attributes(doc, e, kCartesianNames, out.rsol);
    } else if (e.name == "AIPos") {
      seen = &out.has_aipos;
      if (!*seen) error = read_attributes(doc, e, kAxisNames, out.aipos);
    } else if (e.name == "Delay") {
      seen = &out.has_delay;
      if (!*seen) {
        if (!doc.has_attribute(e, "D")) error = ParseError::kMissingAttribute;
        else if (!parse_integer(doc.attribute(e, "D"), out.delay)) error = ParseError::kBadNumber;
      }
    } else if (e.name == "Digin") {
      seen = &out.has_digin;
      if (!*seen && !parse_integer(e.text, out.digin)) error = ParseError::kBadNumber;
    } else if (e.name == "IPOC") {
      seen = &has_ipoc;
      if (!*seen) error = parse_ipoc(e.text, out.ipoc);
    } else {
      continue;  // an element loadcomp does not use
    }
    if (*seen) return ParseError::kDuplicateElement;
    if (error != ParseError::kNone) return error;
    *seen = true;
  }
  return has_ipoc ? ParseError::kNone : ParseError::kMissingIpoc;
}

std::size_t encode_sensor_message(const SenFormat& format, const Cartesian& correction,
                                  bool stop, const Ipoc& ipoc, std::span<char> out) noexcept {
  char* p = out.data();
  char* const end = out.data() + out.size();
  std::string_view stop_element, stop_attribute;
  split_tag(format.stop_tag, stop_element, stop_attribute);
  const bool ok =
      put(p, end, "<Sen Type=\"") && put(p, end, format.type) && put(p, end, "\"><") &&
      put(p, end, format.correction_tag) &&
      put_attributes(p, end, kCartesianNames, correction, format.precision) && put(p, end, " />") &&
      (stop_element.empty() ||
       (stop_attribute.empty()
            ? put(p, end, "<") && put(p, end, stop_element) && put(p, end, ">") &&
                  put(p, end, stop ? "1" : "0") && put(p, end, "</") && put(p, end, stop_element) &&
                  put(p, end, ">")
            : put(p, end, "<") && put(p, end, stop_element) && put(p, end, " ") &&
                  put(p, end, stop_attribute) && put(p, end, stop ? "=\"1\" />" : "=\"0\" />"))) &&
      put(p, end, "<IPOC>") && put(p, end, ipoc.text()) && put(p, end, "</IPOC></Sen>");
  return ok && ipoc.length > 0 ? static_cast<std::size_t>(p - out.data()) : 0;
}

ParseError parse_sensor_message(std::string_view xml, std::string_view correction_tag,
                                std::string_view stop_tag, SensorMessage& out) noexcept {
  if (xml.size() > kMaxDatagramSize) return ParseError::kTooLong;
  Document doc;
  if (const ParseError e = Parser(xml, doc).run(); e != ParseError::kNone) return e;
  const Element& root = doc.elements[0];
  if (root.name != "Sen") return ParseError::kWrongRoot;
  out = SensorMessage{};
  const std::string_view type = doc.attribute(root, "Type");
  out.type_length = static_cast<std::uint8_t>(std::min(type.size(), out.type.size() - 1));
  if (out.type_length > 0) std::memcpy(out.type.data(), type.data(), out.type_length);
  std::string_view stop_element, stop_attribute;
  split_tag(stop_tag, stop_element, stop_attribute);
  bool has_ipoc = false;
  for (std::size_t i = 1; i < doc.element_count; ++i) {
    const Element& e = doc.elements[i];
    if (e.depth != 1) continue;
    if (e.name == correction_tag) {
      if (out.has_correction) return ParseError::kDuplicateElement;
      if (const ParseError err = read_attributes(doc, e, kCartesianNames, out.correction);
          err != ParseError::kNone)
        return err;
      out.has_correction = true;
    } else if (!stop_element.empty() && e.name == stop_element) {
      if (out.has_stop) return ParseError::kDuplicateElement;
      std::int64_t flag = 0;
      if (!stop_attribute.empty() && !doc.has_attribute(e, stop_attribute))
        return ParseError::kMissingAttribute;
      if (!parse_integer(stop_attribute.empty() ? e.text : doc.attribute(e, stop_attribute), flag))
        return ParseError::kBadNumber;
      out.has_stop = true;
      out.stop = flag != 0;
    } else if (e.name == "IPOC") {
      if (has_ipoc) return ParseError::kDuplicateElement;
      if (const ParseError err = parse_ipoc(e.text, out.ipoc); err != ParseError::kNone) return err;
      has_ipoc = true;
    }
  }
  return has_ipoc ? ParseError::kNone : ParseError::kMissingIpoc;
}

std::size_t encode_robot_message(const RobotMessage& m, int precision,
                                 std::span<char> out) noexcept {
  char* p = out.data();
  char* const end = out.data() + out.size();
  bool ok = put(p, end, "<Rob Type=\"KUKA\">");
  if (m.has_rist)
    ok = ok && put(p, end, "<RIst") && put_attributes(p, end, kCartesianNames, m.rist, precision) &&
         put(p, end, " />");
  if (m.has_rsol)
    ok = ok && put(p, end, "<RSol") && put_attributes(p, end, kCartesianNames, m.rsol, precision) &&
         put(p, end, " />");
  if (m.has_aipos)
    ok = ok && put(p, end, "<AIPos") && put_attributes(p, end, kAxisNames, m.aipos, precision) &&
         put(p, end, " />");
  if (m.has_delay)
    ok = ok && put(p, end, "<Delay D=\"") && put_integer(p, end, m.delay) && put(p, end, "\" />");
  if (m.has_digin)
    ok = ok && put(p, end, "<Digin>") && put_integer(p, end, m.digin) && put(p, end, "</Digin>");
  ok = ok && put(p, end, "<IPOC>") && put(p, end, m.ipoc.text()) && put(p, end, "</IPOC></Rob>");
  return ok ? static_cast<std::size_t>(p - out.data()) : 0;
}

}  // namespace loadcomp::drivers::rsi
