// The length rule of DESIGN.md as a test: the function bodies of a C++ source found by a small
// brace matcher (as tests/include_scan.h reads the includes), each with its name and lines.
//
// A brace opens a function body when it follows a parameter list (possibly with const, override,
// noexcept, a trailing return type or a constructor's initialisers between) not introduced by
// if, for, while, switch or catch, or a lambda's capture list; every other brace opens a block.
// Comments, string and character literals and preprocessor lines are not code.
#pragma once

#include <cctype>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace vwc::tests {

// One function body: its name (the word before its parameter list, "lambda" for a lambda), the
// line of its parameter list (of the capture list for a lambda without one) and of its last brace.
struct FunctionSpan {
  std::string name;
  int first_line = 0;
  int last_line = 0;
  int Lines() const { return last_line - first_line + 1; }
};

namespace function_scan {

inline bool IsWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Blanks `text` from `begin` up to `end` (exclusive), keeping its newlines.
inline void Blank(std::string& text, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end && i < text.size(); ++i)
    if (text[i] != '\n') text[i] = ' ';
}

// The end (one past) of the literal that opens at `i` with a quote: "...", '...' or R"d(...)d".
inline std::size_t LiteralEnd(const std::string& t, std::size_t i, bool raw) {
  if (raw) {
    const std::size_t open = t.find('(', i);
    if (open == std::string::npos) return t.size();
    const std::string close = ")" + t.substr(i + 1, open - i - 1) + "\"";
    const std::size_t end = t.find(close, open);
    return end == std::string::npos ? t.size() : end + close.size();
  }
  const char quote = t[i];
  std::size_t k = i + 1;
  while (k < t.size() && t[k] != quote && t[k] != '\n') k += t[k] == '\\' ? 2 : 1;
  return std::min(k + 1, t.size());
}

// Whether the quote at `i` is a digit separator (1'000): the token before it starts with a digit.
inline bool DigitSeparator(const std::string& t, std::size_t i) {
  std::size_t k = i;
  while (k > 0 && (IsWordChar(t[k - 1]) || t[k - 1] == '\'' || t[k - 1] == '.')) --k;
  return k < i && std::isdigit(static_cast<unsigned char>(t[k]));
}

}  // namespace function_scan

// `text` with its comments, string and character literals and preprocessor lines blanked (each of
// their characters a space, newlines kept), so that what is left is code on the same lines.
inline std::string CodeOnly(std::string t) {
  using namespace function_scan;
  bool line_start = true;
  for (std::size_t i = 0; i < t.size();) {
    const char c = t[i];
    const char next = i + 1 < t.size() ? t[i + 1] : '\0';
    std::size_t end = i;
    if (line_start && c == '#') {
      // a directive, with its continuation lines
      while (end < t.size() && !(t[end] == '\n' && t[end - 1] != '\\')) ++end;
    } else if (c == '/' && next == '/') {
      end = t.find('\n', i);
      if (end == std::string::npos) end = t.size();
    } else if (c == '/' && next == '*') {
      end = t.find("*/", i + 2);
      end = end == std::string::npos ? t.size() : end + 2;
    } else if (c == '"') {
      const bool raw = i > 0 && t[i - 1] == 'R' &&
                       (i < 2 || !IsWordChar(t[i - 2]) || t[i - 2] == '8' || t[i - 2] == 'L' ||
                        t[i - 2] == 'u' || t[i - 2] == 'U');
      end = LiteralEnd(t, i, raw);
    } else if (c == '\'' && !DigitSeparator(t, i)) {
      end = LiteralEnd(t, i, false);
    }
    if (end > i) {
      Blank(t, i, end);
      i = end;
      continue;
    }
    if (c == '\n')
      line_start = true;
    else if (!std::isspace(static_cast<unsigned char>(c)))
      line_start = false;
    ++i;
  }
  return t;
}

namespace function_scan {

// The last non-space position before `i` (npos: none).
inline std::size_t Back(const std::string& code, std::size_t i) {
  while (i > 0) {
    --i;
    if (!std::isspace(static_cast<unsigned char>(code[i]))) return i;
  }
  return std::string::npos;
}

// The start of the word that ends at `i`.
inline std::size_t WordStart(const std::string& code, std::size_t i) {
  while (i > 0 && IsWordChar(code[i - 1])) --i;
  return i;
}

// The opening bracket that matches the closing one at `i` (npos: none).
inline std::size_t Opener(const std::string& code, std::size_t i) {
  const char close = code[i];
  const char open = close == ')' ? '(' : close == ']' ? '[' : '{';
  int depth = 0;
  for (std::size_t k = i + 1; k-- > 0;) {
    if (code[k] == close) ++depth;
    if (code[k] == open && --depth == 0) return k;
  }
  return std::string::npos;
}

// Before a brace, skipped back over: the qualifiers after a parameter list and a trailing return
// type. Returns the position left of them.
inline std::size_t SkipQualifiers(const std::string& code, std::size_t k) {
  static const std::set<std::string> kQualifiers = {"const",   "override", "final", "noexcept",
                                                    "mutable", "volatile", "try"};
  while (k != std::string::npos) {
    if (IsWordChar(code[k])) {
      const std::size_t start = WordStart(code, k);
      if (kQualifiers.count(code.substr(start, k + 1 - start))) {
        k = Back(code, start);
        continue;
      }
    }
    if (code[k] == ')') {
      // noexcept(...)
      const std::size_t open = Opener(code, k);
      const std::size_t before = open == std::string::npos ? open : Back(code, open);
      if (before != std::string::npos && IsWordChar(code[before]) &&
          code.substr(WordStart(code, before), before + 1 - WordStart(code, before)) ==
              "noexcept") {
        k = Back(code, WordStart(code, before));
        continue;
      }
    }
    // a trailing return type: "-> type" (words, ::, <>, *, &, commas, spaces)
    auto arrow = [&code](std::size_t t) { return t > 0 && code[t] == '>' && code[t - 1] == '-'; };
    std::size_t t = k;
    while (t > 0 && !arrow(t) &&
           (IsWordChar(code[t]) || std::isspace(static_cast<unsigned char>(code[t])) ||
            std::string(":<>*&,").find(code[t]) != std::string::npos))
      --t;
    if (t != k && arrow(t)) {
      k = Back(code, t - 1);
      continue;
    }
    return k;
  }
  return k;
}

// The word or operator ending at `k` that names the function whose parameter list opens right
// after it, with its qualifiers ("Engine::ProcessFrame", "operator==", "~Engine").
inline std::string NameBefore(const std::string& code, std::size_t k) {
  std::size_t start = k + 1;
  if (!IsWordChar(code[k])) {
    // an operator: the word "operator" a few characters before
    const std::size_t op = code.rfind("operator", k);
    if (op == std::string::npos || k - op > 12) return "?";
    start = op;
  } else {
    start = WordStart(code, k);
  }
  // qualifiers: A::B::~C
  while (start > 0) {
    std::size_t s = start;
    if (code[s - 1] == '~') --s;
    if (s >= 2 && code[s - 1] == ':' && code[s - 2] == ':' && s >= 3 && IsWordChar(code[s - 3]))
      start = WordStart(code, s - 3);
    else {
      start = s;
      break;
    }
  }
  return code.substr(start, k + 1 - start);
}

enum class BraceKind { kBlock, kFunction, kLambda };

struct Brace {
  BraceKind kind = BraceKind::kBlock;
  std::string name;
  std::size_t first = 0;  // where its span starts: the parameter list, or the capture list
};

// A constructor's initialisers before its body: from the last one back to the parameter list.
// `open` is the bracket of the entry whose word ends at `word_end`; returns the parameter list's
// opening parenthesis and the constructor's name end, or leaves them when it is no initialiser.
inline void SkipInitialisers(const std::string& code, std::size_t& open, std::size_t& word_end) {
  for (int guard = 0; guard < 1000; ++guard) {
    const std::size_t r = Back(code, WordStart(code, word_end));
    if (r == std::string::npos) return;
    const bool colon = code[r] == ':' && (r == 0 || code[r - 1] != ':');
    if (code[r] != ',' && !colon) return;
    const std::size_t prev = Back(code, r);
    if (prev == std::string::npos || (code[prev] != ')' && code[prev] != '}')) return;
    const std::size_t prev_open = Opener(code, prev);
    if (prev_open == std::string::npos) return;
    const std::size_t prev_word = Back(code, prev_open);
    if (prev_word == std::string::npos || !IsWordChar(code[prev_word])) return;
    open = prev_open, word_end = prev_word;
    if (colon) return;  // the parameter list and the constructor's name
  }
}

// What the brace at `b` opens.
inline Brace Classify(const std::string& code, std::size_t b) {
  static const std::set<std::string> kControl = {"if",       "for",       "while",   "switch",
                                                 "catch",    "constexpr", "return",  "sizeof",
                                                 "decltype", "alignof",   "requires"};
  Brace brace;
  std::size_t k = SkipQualifiers(code, Back(code, b));
  if (k == std::string::npos) return brace;
  if (code[k] == ']') {
    // a capture list without parameters, unless it subscripts (a[i]) or sizes an array (int a[3])
    const std::size_t open = Opener(code, k);
    const std::size_t before = open == std::string::npos ? open : Back(code, open);
    if (open == std::string::npos) return brace;
    const bool after_word =
        before != std::string::npos &&
        (IsWordChar(code[before]) || code[before] == ']' || code[before] == ')');
    const bool after_return =
        after_word && IsWordChar(code[before]) &&
        code.substr(WordStart(code, before), before + 1 - WordStart(code, before)) == "return";
    if (after_word && !after_return) return brace;
    return {BraceKind::kLambda, "lambda", open};
  }
  if (code[k] == '}') {
    // a constructor whose last initialiser is braced: a_{x} {
    std::size_t open = Opener(code, k);
    std::size_t q = open == std::string::npos ? open : Back(code, open);
    if (q == std::string::npos || !IsWordChar(code[q])) return brace;
    const std::size_t entry = open;
    SkipInitialisers(code, open, q);
    if (open == entry) return brace;
    return {BraceKind::kFunction, NameBefore(code, q), open};
  }
  if (code[k] != ')') return brace;
  std::size_t open = Opener(code, k);
  if (open == std::string::npos) return brace;
  std::size_t q = Back(code, open);
  if (q == std::string::npos) return brace;
  const std::size_t subscript = code[q] == ']' ? Opener(code, q) : std::string::npos;
  const std::size_t op = subscript == std::string::npos ? subscript : Back(code, subscript);
  const bool subscript_operator =
      op != std::string::npos && op >= 7 && code.compare(op - 7, 8, "operator") == 0;
  if (code[q] == ']' && !subscript_operator) return {BraceKind::kLambda, "lambda", subscript};
  if (IsWordChar(code[q])) {
    const std::string word = code.substr(WordStart(code, q), q + 1 - WordStart(code, q));
    if (kControl.count(word)) return brace;
    SkipInitialisers(code, open, q);
  }
  return {BraceKind::kFunction, NameBefore(code, q), open};
}

}  // namespace function_scan

// Every function body and lambda of a C++ source, in the order their bodies close.
inline std::vector<FunctionSpan> FunctionSpans(const std::string& text) {
  using namespace function_scan;
  const std::string code = CodeOnly(text);
  // the line of every position
  std::vector<int> line_of(code.size() + 1, 1);
  for (std::size_t i = 0; i < code.size(); ++i)
    line_of[i + 1] = line_of[i] + (code[i] == '\n' ? 1 : 0);
  std::vector<FunctionSpan> spans;
  std::vector<Brace> open;
  for (std::size_t i = 0; i < code.size(); ++i) {
    if (code[i] == '{') open.push_back(Classify(code, i));
    if (code[i] != '}' || open.empty()) continue;
    const Brace b = open.back();
    open.pop_back();
    if (b.kind != BraceKind::kBlock) spans.push_back({b.name, line_of[b.first], line_of[i]});
  }
  return spans;
}

}  // namespace vwc::tests
