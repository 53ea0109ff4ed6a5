#include "pcofm/fmap/problem_io.h"

#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pcofm/error.h"
#include "pcofm/mesh/atomic_file.h"
#include "pcofm/mesh/npy.h"

namespace pcofm {
namespace {

// A file name for a term's matrix: the name with anything unusual replaced.
std::string FileName(const std::string& term, const std::string& matrix) {
  std::string s;
  for (char c : term)
    s.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ? c : '_');
  return s + "." + matrix + ".npy";
}

}  // namespace

void SaveProblem(const FunctionalMapProblem& problem, const std::string& dir,
                 const Eigen::MatrixXd* start) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir, "cannot create the directory: " + ec.message());
  nlohmann::ordered_json j;
  j["format"] = "pcofm-problem";
  j["version"] = 1;
  j["k"] = problem.k();
  j["terms"] = nlohmann::ordered_json::array();
  int index = 0;
  for (const auto& t : problem.terms()) {
    nlohmann::ordered_json e;
    e["name"] = t.name;
    e["kind"] = t.term->kind();
    e["weight"] = t.weight;
    // Distinct file stems even when two names map to the same characters.
    const std::string stem = std::to_string(index++) + "_" + t.name;
    auto save = [&](const std::string& key, const Eigen::MatrixXd& M) {
      const std::string file = FileName(stem, key);
      SaveNpy(dir + "/" + file, M);
      e[key] = file;
    };
    if (const auto* lin = dynamic_cast<const LinearTerm*>(t.term.get())) {
      e["type"] = "linear";
      e["columns"] = lin->num_columns();
      save("A", lin->A());
      save("B", lin->B());
    } else if (const auto* lap = dynamic_cast<const LaplacianCommutativityTerm*>(t.term.get())) {
      e["type"] = "laplacian";
      save("eigenvalues", lap->eigenvalues());
    } else if (const auto* op = dynamic_cast<const OperatorCommutativityTerm*>(t.term.get())) {
      e["type"] = "operator";
      save("X", op->X());
      save("Y", op->Y());
    } else {
      throw Error(t.name, "a term of kind '" + t.term->kind() +
                              "' cannot be saved (only the built-in linear, laplacian and "
                              "operator terms can)");
    }
    j["terms"].push_back(std::move(e));
  }
  if (start != nullptr) {
    SaveNpy(dir + "/start.npy", *start);
    j["start"] = "start.npy";
  }
  WriteFileAtomically(dir + "/problem.json", [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

LoadedProblem LoadProblem(const std::string& dir) {
  const std::string path = dir + "/problem.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFileToString(path, 64 << 20));
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, std::string("not valid JSON: ") + e.what());
  }
  auto bad = [&](const std::string& problem) { return Error(path, problem); };
  try {
    if (j.value("format", "") != "pcofm-problem") throw bad("not a pcofm problem (format)");
    if (j.value("version", 0) != 1) throw bad("unsupported version (1 is read)");
    const int k = j.at("k").get<int>();
    if (k < 1) throw bad("k must be >= 1");
    LoadedProblem out;
    out.problem = FunctionalMapProblem(k);
    auto matrix = [&](const nlohmann::json& e, const char* key) {
      const std::string file = e.at(key).get<std::string>();
      if (file.find('/') != std::string::npos || file.find("..") != std::string::npos)
        throw bad("matrix file names must be plain names in the problem's directory");
      return LoadNpy(dir + "/" + file);
    };
    for (const auto& e : j.at("terms")) {
      const std::string name = e.at("name").get<std::string>();
      const std::string type = e.at("type").get<std::string>();
      const double weight = e.at("weight").get<double>();
      try {
        if (type == "linear") {
          const std::string kind = e.value("kind", "descriptor");
          out.problem.AddTerm(
              name, std::make_shared<LinearTerm>(matrix(e, "A"), matrix(e, "B"), kind), weight);
        } else if (type == "laplacian") {
          const Eigen::MatrixXd l = matrix(e, "eigenvalues");
          if (l.cols() != 1) throw Error(name, "eigenvalues must be a vector");
          out.problem.AddLaplacianCommutativity(name, l.col(0), weight);
        } else if (type == "operator") {
          out.problem.AddOperatorCommutativity(name, matrix(e, "X"), matrix(e, "Y"), weight);
        } else {
          throw bad("term '" + name + "' has an unknown type '" + type + "'");
        }
      } catch (const Error& err) {
        if (err.subject() == path) throw;
        throw bad("term '" + name + "': " + err.what());
      }
    }
    if (j.contains("start")) {
      out.start = matrix(j, "start");
      if (out.start.rows() != k || out.start.cols() != k) throw bad("start must be k x k");
    }
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("malformed: ") + e.what());
  }
}

}  // namespace pcofm
