#pragma once
// The vocabulary of a stage's schema visitor (Drake's Serialize pattern): a
// stage's config struct has, beside it, a template
//
//   template <class A> void visitSchema(A& a, MyStageConfig& c) {
//     a.number("gain", c.gain, between(0, 10, "0..10"));
//     a.choice("mode", c.mode);  // an enum with a name table (core/enum_names.hpp)
//   }
//
// that names each key, its field and its range once; the scenario's archives
// (scenario.cpp: the YAML reader with file, key and line in every error, the
// writer of scenario.resolved.yaml, the key list) walk it.  An archive offers
// number, integer, boolean, text, choice, vector<N>, section, optionalSection,
// list and require (a cross-check on keys already read).
#include <functional>

namespace reemvs {

// A numeric range, with the text error messages quote.  Every numeric key has
// a physically meaningful range, stated beside it in scenarios/reference.yaml:
// beyond it a value is a wrong file, not an experiment (1e308 seconds).
struct Range {
  std::function<bool(double)> ok;  // empty: any finite value
  const char* text = "";
};
inline const Range kAny{nullptr, ""};
inline const Range kPositive{[](double v) { return v > 0.0; }, "> 0"};
inline const Range kNonNegative{[](double v) { return v >= 0.0; }, ">= 0"};
inline const Range kProbability{[](double v) { return v >= 0.0 && v <= 1.0; }, "0..1"};
// [lo, hi], both included.
inline Range between(double lo, double hi, const char* text) {
  return Range{[lo, hi](double v) { return v >= lo && v <= hi; }, text};
}
// (lo, hi].
inline Range above(double lo, double hi, const char* text) {
  return Range{[lo, hi](double v) { return v > lo && v <= hi; }, text};
}

}  // namespace reemvs
