// OCP-QP problem files: the shipped problem loads with its sizes, bounds and constant, and a
// malformed file names the file, the key and what was wrong.
#include "slung/io/qp_problem_json.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace slung::io {
namespace {

const std::string kProblem = std::string(SLUNG_SOURCE_DIR) + "/data/qp/uav_payload_N100.json";

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A file per test and process, so parallel runs never share one.
std::string writeTemp(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string("qp_") + info->name() + "_" + std::to_string(getpid()) + ".json";
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::ofstream(path) << text;
  return path;
}

// The error of loading the shipped file with `from` replaced by `to` (regex), temp path stripped.
std::string errorOf(const std::string& from, const std::string& to) {
  const std::string path = writeTemp(std::regex_replace(readAll(kProblem), std::regex(from), to));
  try {
    loadQpProblem(path);
  } catch (const QpFileError& e) {
    std::filesystem::remove(path);
    EXPECT_EQ(e.file(), path);
    return e.key() + ": " + e.message();
  }
  std::filesystem::remove(path);
  return "no error";
}

TEST(QpProblemFile, ShippedProblemLoads) {
  const qp::OcpQp qp = loadQpProblem(kProblem);
  EXPECT_EQ(qp.dims.N, 100);
  EXPECT_EQ(qp.dims.nx, 12);
  EXPECT_EQ(qp.dims.nu, 3);
  EXPECT_EQ(qp.dims.nbu[0], 3);
  EXPECT_EQ(qp.dims.nsx[0], 0);  // soft state bounds on stages 1..N
  EXPECT_EQ(qp.dims.nsx[1], 2);
  EXPECT_TRUE(qp::checkData(qp).ok()) << qp::checkData(qp).message;
  EXPECT_GT(qp.constant, 0.0);  // the ½ xrefᵀQ xref terms: the file's reference is not 0
}

TEST(QpProblemFile, OtherHorizonIsRebuilt) {
  const qp::OcpQp qp = loadQpProblem(kProblem, 250);
  EXPECT_EQ(qp.dims.N, 250);
  EXPECT_EQ(static_cast<int>(qp.stage.size()), 251);
  EXPECT_TRUE(qp::checkData(qp).ok()) << qp::checkData(qp).message;
  // A shorter step than the file's: the rebuilt A is closer to the identity.
  const qp::OcpQp file = loadQpProblem(kProblem);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(12, 12);
  EXPECT_LT((qp.stage[0].A - I).norm(), (file.stage[0].A - I).norm());
}

TEST(QpProblemFile, MalformedFilesNameTheKey) {
  EXPECT_EQ(errorOf("\"nx\"", "\"n_x\""), "nx: missing");
  EXPECT_EQ(errorOf("\"idxbu\": \\[[^\\]]*\\]", "\"idxbu\": [0, 1, 7]"),
            "idxbu[2]: 7 is out of range [0, 2]");
  EXPECT_EQ(errorOf("\"x0\": \\[", "\"x0\": [1, "), "x0: has 13 elements, expected 12");
  EXPECT_EQ(errorOf("\"uref\": \\[\\s*[-0-9.e]+", "\"uref\": [\"a\""), "uref[0]: expected a number, got \"a\"");
  EXPECT_EQ(errorOf("\"N\": [0-9]+", "\"N\": 0"), "N: 0 is out of range [1, 1000000]");
}

TEST(QpProblemFile, UnreadableFiles) {
  EXPECT_THROW(loadQpProblem("/nonexistent/problem.json"), QpFileError);
  const std::string path = writeTemp("{ not json");
  try {
    loadQpProblem(path);
    ADD_FAILURE() << "no error";
  } catch (const QpFileError& e) {
    EXPECT_EQ(e.key(), "");
    EXPECT_NE(e.message().find("not valid JSON"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(QpProblemFile, ReferenceProblemIsFoundBesideTheProgram) {
  // A build tree: <root>/build/bin/slung finds <root>/data/qp/uav_payload_N100.json.
  const std::string exe = std::string(SLUNG_SOURCE_DIR) + "/build-of-test/bin/slung";
  const std::string found = findReferenceQpProblem(exe);
  EXPECT_EQ(std::filesystem::path(found), std::filesystem::path(kProblem).lexically_normal());
}

TEST(QpProblemFile, ReferenceProblemIsFoundInTheSourceTreeOfABuildOutsideIt) {
  // A build directory elsewhere: nothing beside the program, the source tree has it.
  const std::string exe = (std::filesystem::temp_directory_path() / "no-such-build/bin/slung").string();
  EXPECT_EQ(findReferenceQpProblem(exe, "/no-such-source"), "");
  const std::string found = findReferenceQpProblem(exe, SLUNG_SOURCE_DIR);
  EXPECT_EQ(std::filesystem::path(found), std::filesystem::path(kProblem).lexically_normal());
}

}  // namespace
}  // namespace slung::io
