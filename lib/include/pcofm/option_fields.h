// pcofm/option_fields.h - the one declaration of every option: its name, one line of
// documentation, the member it sets, its valid range or its choices.
//
// Every options struct S of a stage has, beside it in its own header,
//
//   template <class Fields> void DeclareFields(Fields& f, S& o) {
//     f.Int("k", &o.k, "number of Laplace-Beltrami eigenpairs", Bounds::Between(1, 100000));
//     f.Double("tolerance", &o.tolerance, "relative residual", Bounds::Positive());
//     f.Bool("normalize", &o.normalize, "divide by the maximum");
//     f.Choice("solver", &o.solver, "factorisation", {{"cholmod", ShiftInvertSolver::kCholmod},
//     ...}); f.Group("icp", &o.icp);   // IcpOptions' own fields, named "icp.<field>"
//   }
//
// listing each member once, in a stable order. The default of a field is its value in a
// default-constructed struct. Everything that names options is generated from these
// lists (options.h): SetDetectOption / GetDetectOption, ListDetectOptions and
// `pcofm detect --list-options`, JSON and YAML option files, the Python keyword
// arguments (pcofm.detect(..., basis={"k": 60})) and DetectOptions::IsValid, which
// checks every field against its Bounds or choices and names the first bad one. A
// member that is not declared cannot be set by name; the few that are not (callbacks,
// pointers, thread counts the detector derives from DetectOptions::num_threads) say so
// beside the struct.
//
// `Fields` is any class with those five member functions (options.cpp has the
// registry's); nothing here depends on it, so a stage header only includes this file.
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace pcofm {

// A closed or half-open interval of valid values; ints use the same (exactly).
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself is not valid

  static Bounds Any() { return {}; }
  static Bounds AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false}; }
  static Bounds AtMost(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false}; }
  static Bounds Positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Bounds Between(double lo, double hi) { return {lo, hi, false}; }
  // (lo, hi]
  static Bounds Above(double lo, double hi = std::numeric_limits<double>::infinity()) {
    return {lo, hi, true};
  }

  bool Contains(double x) const {
    if (std::isnan(x)) return false;
    return (lo_open ? x > lo : x >= lo) && x <= hi;
  }
  // "any", ">= 1", "> 0", "in [0, 1]", "in (0, 1]".
  std::string ToString() const {
    std::ostringstream os;
    os.precision(12);
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (!has_lo && !has_hi) return "any";
    if (!has_hi) {
      os << (lo_open ? "> " : ">= ") << lo;
    } else if (!has_lo) {
      os << "<= " << hi;
    } else {
      os << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    }
    return os.str();
  }
};

}  // namespace pcofm
