// NLopt's algorithms and results by name (optimize/nlopt_names.h), shared by the layout search and
// the calibration: every name maps to NLopt's own code and back, and an unknown name is refused.
#include <gtest/gtest.h>

#include <nlopt.hpp>

#include "silosense/io/errors.h"
#include "silosense/optimize/nlopt_names.h"
#include "silosense/optimize/search.h"

namespace silosense::optimize {
namespace {

TEST(NloptNames, AlgorithmNamesMapToNloptCodes) {
  EXPECT_EQ(nlopt_algorithm_code("bobyqa"), nlopt::LN_BOBYQA);
  EXPECT_EQ(nlopt_algorithm_code("cobyla"), nlopt::LN_COBYLA);
  EXPECT_EQ(nlopt_algorithm_code("neldermead"), nlopt::LN_NELDERMEAD);
  EXPECT_EQ(nlopt_algorithm_code("direct-l"), nlopt::GN_DIRECT_L);
  EXPECT_EQ(nlopt_algorithm_code("crs2"), nlopt::GN_CRS2_LM);
  EXPECT_EQ(nlopt_algorithm_code("isres"), nlopt::GN_ISRES);
  EXPECT_EQ(nlopt_algorithm_code("mlsl"), nlopt::G_MLSL_LDS);
  EXPECT_EQ(nlopt_algorithm_names().size(), 7u);
  // The search's own names are all NLopt's.
  for (auto a : {LocalAlgorithm::kBobyqa, LocalAlgorithm::kCobyla})
    EXPECT_NO_THROW(nlopt_algorithm_code(algorithm_name(a)));
  for (auto a : {GlobalAlgorithm::kDirectL, GlobalAlgorithm::kCrs2, GlobalAlgorithm::kIsres,
                 GlobalAlgorithm::kMlsl})
    EXPECT_NO_THROW(nlopt_algorithm_code(algorithm_name(a)));
  try {
    nlopt_algorithm_code("lbfgs");
    FAIL() << "expected io::InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'lbfgs'; valid: bobyqa, cobyla, neldermead, direct-l"),
              std::string::npos)
        << e.what();
  }
}

TEST(NloptNames, ResultsInWords) {
  EXPECT_EQ(nlopt_result_name(nlopt::XTOL_REACHED), "xtol reached");
  EXPECT_EQ(nlopt_result_name(nlopt::MAXEVAL_REACHED), "maxeval reached");
  EXPECT_EQ(nlopt_result_name(nlopt::ROUNDOFF_LIMITED), "roundoff limited");
  EXPECT_EQ(nlopt_result_name(nlopt::FORCED_STOP), "stopped by callback");
  EXPECT_EQ(nlopt_result_name(-99), "nlopt code -99");
}

}  // namespace
}  // namespace silosense::optimize
