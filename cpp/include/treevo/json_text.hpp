#pragma once
// Checks on a policy document's raw bytes that every reader (Python's
// Policy.load, treevo-eval) runs before its JSON parser, so that the readers
// agree on what they refuse and say it in the same words, and so that no
// parser recurses through a nesting bomb.
#include <cstddef>
#include <string>
#include <string_view>

namespace treevo {

// Throws SpecError for a UTF-8 byte order mark ("expected JSON text without a
// byte order mark, ..."), bytes that are not UTF-8 ("expected UTF-8 text, got
// byte 0xff at line 3, column 7"), or objects and arrays nested deeper than
// kMaxNesting (named by the top-level field they are under: "tree: expected
// at most 264 nested levels of objects and arrays, got more"), or an object
// with a key twice, compared as decoded ("tree.left: expected each key once in
// an object, got \"weights\" twice"): JSON parsers differ on which value such
// a key keeps, so the readers would read two policies from one file.
// Iterative: any depth is scanned in constant stack. Everything else is the
// parser's to judge.
void check_json_text(std::string_view text);

// Input echoed in a message: at most `max_chars` characters, control
// characters and bytes that are not UTF-8 escaped (\n, \x00, \xff), and a cut
// one ends in "..." with its full length, so a 5,000-digit number or a NUL
// byte neither floods nor truncates the one-line message.
std::string excerpt(std::string_view text, std::size_t max_chars = 40);

// The message check_json_text and the Python data reader give for nesting
// deeper than kMaxNesting.
std::string_view nesting_problem();

}  // namespace treevo
