// pcofm/error.h - the one exception type the library throws.
//
// Every failure the user can cause (a bad file, a bad option, an input array of
// the wrong shape) is reported as pcofm::Error with two parts:
//   subject  what the problem is about: a file path, "options", an argument name;
//   problem  one short sentence, lower case, no trailing period.
// what() is "subject: problem", so the CLI prints "pcofm: " + what() as its
// single error line. Internal invariant violations use CHECK (glog) instead.
#pragma once

#include <stdexcept>
#include <string>

namespace pcofm {

class Error : public std::runtime_error {
 public:
  Error(std::string subject, std::string problem)
      : std::runtime_error(subject + ": " + problem),
        subject_(std::move(subject)),
        problem_(std::move(problem)) {}

  const std::string& subject() const { return subject_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string subject_;
  std::string problem_;
};

}  // namespace pcofm
