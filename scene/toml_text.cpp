#include "scene/toml_text.h"

#include <algorithm>
#include <array>
#include <cstdio>

namespace gt::scene {

namespace {

// The code point of the UTF-8 sequence at `s`, described; a byte of no valid sequence alone.
// The bytes of the valid UTF-8 sequence at `s`, or 0.
std::size_t utf8Length(std::string_view s) {
  const auto lead = static_cast<unsigned char>(s[0]);
  const std::size_t length = lead >= 0xF5   ? 0
                             : lead >= 0xF0 ? 4
                             : lead >= 0xE0 ? 3
                             : lead >= 0xC2 ? 2
                                            : 0;
  if (length == 0 || s.size() < length) return 0;
  for (std::size_t k = 1; k < length; ++k)
    if ((static_cast<unsigned char>(s[k]) & 0xC0u) != 0x80u) return 0;
  return length;
}

std::string describeCharacter(std::string_view s) {
  const auto lead = static_cast<unsigned char>(s[0]);
  const int length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC2 ? 2 : 0;
  std::array<char, 32> buf{};
  bool valid = length > 0 && s.size() >= static_cast<std::size_t>(length) && lead < 0xF5;
  char32_t cp = length == 2 ? lead & 0x1Fu : length == 3 ? lead & 0x0Fu : lead & 0x07u;
  for (int k = 1; valid && k < length; ++k) {
    const auto c = static_cast<unsigned char>(s[static_cast<std::size_t>(k)]);
    valid = (c & 0xC0u) == 0x80u;
    cp = (cp << 6) | (c & 0x3Fu);
  }
  if (!valid) {
    std::snprintf(buf.data(), buf.size(), "byte 0x%02X", lead);
    return buf.data();
  }
  std::snprintf(buf.data(), buf.size(), "U+%04X ", static_cast<unsigned>(cp));
  return std::string(buf.data()) + "'" + std::string(s.substr(0, length)) + "'";
}

}  // namespace

std::string TomlTextProblem::message() const {
  if (notUtf8)
    return "TOML syntax error: the " + character +
           " is not part of a UTF-8 character; allowed: a TOML file is UTF-8 throughout";
  return "TOML syntax error: the character " + character +
         " is outside a quoted string; allowed: characters beyond ASCII only in quoted strings "
         "and comments (a key that needs one is quoted: \"vélocité\" = 1)";
}

std::optional<TomlTextProblem> nonAsciiOutsideStrings(std::string_view text) {
  enum class In { Code, Comment, Basic, Literal, MultiBasic, MultiLiteral };
  In in = In::Code;
  // The last character of code before this one, spaces and tabs aside ('\n' at a line's start).
  // A quote opens a string only where a key or a value may begin; elsewhere ("12"é) toml++ reads
  // it as part of a bare token and classifies what follows, so the check must too.
  char before = '\n';
  int line = 1;
  std::size_t lineStart = 0;
  const auto at = [&](std::size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  // A byte-order mark may open the text (toml++ skips it, as the TOML spec's parsers do).
  const std::size_t first = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  const auto columnOf = [&](std::size_t i) {
    int column = 1;
    for (std::size_t k = std::max(lineStart, first); k < i; ++k)
      column += (static_cast<unsigned char>(text[k]) & 0xC0u) != 0x80u ? 1 : 0;
    return column;
  };
  for (std::size_t i = first; i < text.size(); ++i) {
    const char c = text[i];
    // A TOML document is UTF-8 throughout: toml++ leaves a string at a byte that is not, and
    // then classifies what follows as code (fuzz_print_units), so such a byte is refused anywhere.
    if (static_cast<unsigned char>(c) >= 0x80 && in != In::Code) {
      const std::size_t length = utf8Length(text.substr(i));
      if (length == 0)
        return TomlTextProblem{line, columnOf(i), describeCharacter(text.substr(i)), true};
      i += length - 1;  // the rest of the character: nothing for the string's state
      continue;
    }
    if (c == '\n') {
      ++line;
      lineStart = i + 1;
      before = '\n';
      // A comment ends here, and so does a one-line string (unterminated: toml++ says so).
      if (in == In::Comment || in == In::Basic || in == In::Literal) in = In::Code;
      continue;
    }
    switch (in) {
      case In::Code: {
        const bool tokenStart = std::string_view("\n=[{,.").find(before) != std::string_view::npos;
        if (c != ' ' && c != '\t') before = c;
        if (c == '#') {
          in = In::Comment;
        } else if (c == '"' && tokenStart) {
          in = at(i, R"(""")") ? In::MultiBasic : In::Basic;
          if (in == In::MultiBasic) i += 2;
        } else if (c == '\'' && tokenStart) {
          in = at(i, "'''") ? In::MultiLiteral : In::Literal;
          if (in == In::MultiLiteral) i += 2;
        } else if (static_cast<unsigned char>(c) >= 0x80) {
          return TomlTextProblem{line, columnOf(i), describeCharacter(text.substr(i)),
                                 utf8Length(text.substr(i)) == 0};
        }
        break;
      }
      case In::Comment:
        break;
      case In::Basic:
      case In::MultiBasic:
        // An escape's next character is not a quote; a backslash at a line's end (multi-line
        // strings) leaves the newline to be counted.
        if (c == '\\' && i + 1 < text.size() && text[i + 1] != '\n') {
          ++i;
        } else if (in == In::Basic && c == '"') {
          in = In::Code;
        } else if (in == In::MultiBasic && at(i, R"(""")")) {
          i += 2;
          while (i + 1 < text.size() && text[i + 1] == '"') ++i;  // """a""""" ends in quotes
          in = In::Code;
        }
        break;
      case In::Literal:
        if (c == '\'') in = In::Code;
        break;
      case In::MultiLiteral:
        if (at(i, "'''")) {
          i += 2;
          while (i + 1 < text.size() && text[i + 1] == '\'') ++i;
          in = In::Code;
        }
        break;
    }
  }
  return std::nullopt;
}

}  // namespace gt::scene
