// Tests of the confidence models (docs/ALGORITHMS.md §4, include/aags/confidence.hpp): the formulas at
// hand-computed points, monotonicity, the exact inverses against the closed forms, the
// unreachable cases, argument validation, and the `aags confidence` command.
#include "aags/confidence.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"

#include "cli_runner.hpp"

namespace aags {
namespace {

using ::testing::HasSubstr;

const ConfidenceModel kPaper(ConfidenceModel::Kind::kPaper);
const ConfidenceModel kLogistic(ConfidenceModel::Kind::kLogistic);
const ConfidenceModel kHoeffding(ConfidenceModel::Kind::kHoeffding);
const ConfidenceModel kCalibrated(ConfidenceModel::Kind::kCalibrated);
const ConfidenceModel kAll[] = {kPaper, kLogistic, kHoeffding, kCalibrated};

// --- Formulas at hand-computed points --------------------------------------------------------

TEST(ConfidenceFormula, LogisticAtDesignPoints) {
  // ε = 0.2: k_l = 0.2·ln(1/((2/3)·0.8) + 1/2) = 0.2·ln(2.375). N = 5: k_l·N = ln 2.375, so
  // σ = 2.375/3.375 = 19/27 and c = 1.5·19/27 - 1/2 = 5/9.
  EXPECT_NEAR(kLogistic.confidence(0.2, 5), 5.0 / 9.0, 1e-14);
  EXPECT_NEAR(kLogistic.confidence(0.2, 5), 0.556, 5e-4);  // docs/ALGORITHMS.md §4
  // N = 20: e^{-k_l N} = 2.375^{-4}.
  EXPECT_NEAR(kLogistic.confidence(0.2, 20), 1.5 / (1.0 + std::pow(2.375, -4)) - 0.5, 1e-14);
  EXPECT_NEAR(kLogistic.confidence(0.2, 20), 0.954, 5e-4);
  // No samples: σ(0) = 1/2, c = 1/4 whatever ε and k.
  EXPECT_DOUBLE_EQ(kLogistic.confidence(0.7, 0, 5), 0.25);
  // ε = 1: k_l = ∞, so c = 1 for any N > 0.
  EXPECT_DOUBLE_EQ(kLogistic.confidence(1.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(kLogistic.confidence(1.0, 0.0), 0.25);
}

TEST(ConfidenceFormula, PaperAtDesignPoints) {
  // ε = 0.2: k_p = 0.2·ln(23/15)². N = 5: k_p N = ln(23/15)².
  const double l = std::log(23.0 / 15.0);
  EXPECT_NEAR(kPaper.confidence(0.2, 5), 1.0 - (std::exp(-l * l) + 1.0 / 6.0) / 1.25, 1e-14);
  EXPECT_NEAR(kPaper.confidence(0.2, 5), 0.20, 5e-3);  // docs/ALGORITHMS.md §4
  EXPECT_NEAR(kPaper.confidence(0.2, 20), 1.0 - (std::exp(-4 * l * l) + 1.0 / 6.0) / 1.25, 1e-14);
  EXPECT_NEAR(kPaper.confidence(0.2, 20), 0.481, 5e-4);
  // Range [1/15, 13/15): c(ε, 0) = 1 - (7/6)/1.25 = 1/15; N → ∞ gives 1 - (1/6)/1.25 = 13/15.
  EXPECT_NEAR(kPaper.confidence(0.3, 0), 1.0 / 15.0, 1e-15);
  EXPECT_NEAR(kPaper.confidence(0.3, 1e6), 13.0 / 15.0, 1e-15);
  // k_p(5/9) = 0: no amount of samples helps.
  EXPECT_NEAR(kPaper.confidence(5.0 / 9.0, 1e6), 1.0 / 15.0, 1e-9);
  // ε = 1: k_p = ln(1/3)²; independent of k.
  const double l1 = std::log(1.0 / 3.0);
  EXPECT_NEAR(kPaper.confidence(1.0, 2, 7), 1.0 - (std::exp(-2 * l1 * l1) + 1.0 / 6.0) / 1.25, 1e-14);
}

TEST(ConfidenceFormula, HoeffdingIsTheUnionBound) {
  // 1 - 2k·exp(-N ε²/2): ε = 0.2, N = 200, k = 3 gives 1 - 6e^{-4}.
  EXPECT_NEAR(kHoeffding.confidence(0.2, 200, 3), 1.0 - 6.0 * std::exp(-4.0), 1e-14);
  // Clamped at 0 while the bound is vacuous: 1 - 4e^{-0.2} < 0.
  EXPECT_EQ(kHoeffding.confidence(0.2, 10, 2), 0.0);
  // k_eff = max(k, 2): one observed outcome is treated as two.
  EXPECT_EQ(kHoeffding.confidence(0.2, 300, 1), kHoeffding.confidence(0.2, 300, 2));
  EXPECT_NEAR(kHoeffding.confidence(0.2, 300, 1), 1.0 - 4.0 * std::exp(-6.0), 1e-14);
}

TEST(ConfidenceFormula, CalibratedBasics) {
  // No samples: no confidence. k = 1 is treated as k = 2.
  EXPECT_EQ(kCalibrated.confidence(0.5, 0, 3), 0.0);
  EXPECT_EQ(kCalibrated.confidence(0.2, 7, 1), kCalibrated.confidence(0.2, 7, 2));
  // Beyond N_max = 1000 the deviation scales as 1/sqrt(N): c(ε, 4000) = c(2ε, 1000).
  EXPECT_DOUBLE_EQ(kCalibrated.confidence(0.05, 4000, 3), kCalibrated.confidence(0.1, 1000, 3));
  // More outcomes, less confidence (a k-outcome estimate must hold for every outcome).
  EXPECT_GT(kCalibrated.confidence(0.2, 20, 2), kCalibrated.confidence(0.2, 20, 8));
  // k = 2, ε = 0.2: the exact integral (calibration_test) gives 0.4449 at N = 5 and 0.7444 at
  // N = 20 (docs/ALGORITHMS.md §4 quotes a rougher MC: 0.43, 0.73). Tolerance 0.01 = 4.5 standard errors
  // of the 50000-trial table.
  EXPECT_NEAR(kCalibrated.confidence(0.2, 5, 2), 0.4449, 0.01);
  EXPECT_NEAR(kCalibrated.confidence(0.2, 20, 2), 0.7444, 0.01);
}

TEST(ConfidenceFormula, PaperAndLogisticIgnoreOutcomes) {
  for (int k : {1, 2, 5, 12}) {
    EXPECT_EQ(kPaper.confidence(0.3, 17, k), kPaper.confidence(0.3, 17, 2));
    EXPECT_EQ(kLogistic.confidence(0.3, 17, k), kLogistic.confidence(0.3, 17, 2));
  }
}

// --- Monotonicity -----------------------------------------------------------------------------

TEST(ConfidenceMonotone, NonDecreasingInSamplesForEveryModel) {
  for (const ConfidenceModel& model : kAll) {
    for (int k : {1, 2, 3, 8, 16}) {
      for (double epsilon : {0.01, 0.05, 0.1, 0.2, 0.37, 0.5, 0.8, 1.0}) {
        double previous = model.confidence(epsilon, 0, k);
        for (double n = 0.25; n < 5000; n *= 1.07) {
          const double c = model.confidence(epsilon, n, k);
          ASSERT_GE(c, previous - 1e-15) << model.name() << " k=" << k << " eps=" << epsilon << " N=" << n;
          ASSERT_GE(c, 0.0);
          ASSERT_LE(c, 1.0);
          previous = c;
        }
      }
    }
  }
}

TEST(ConfidenceMonotone, NonDecreasingInEpsilonExceptPaper) {
  for (const ConfidenceModel& model : {kLogistic, kHoeffding, kCalibrated}) {
    for (int k : {1, 2, 4, 12}) {
      for (double n : {1.0, 3.0, 10.0, 47.5, 200.0, 1000.0, 3000.0}) {
        double previous = 0.0;
        for (int j = 1; j <= 400; ++j) {
          const double c = model.confidence(j / 400.0, n, k);
          ASSERT_GE(c, previous - 1e-15) << model.name() << " k=" << k << " N=" << n << " eps=" << j / 400.0;
          previous = c;
        }
      }
    }
  }
}

TEST(ConfidenceMonotone, PaperRisesFallsAndRisesInEpsilon) {
  // k_p(ε) = ε·ln(11/6 - 1.5ε)² peaks near ε* ≈ 0.211 (where ln(11/6 - 1.5ε) = 3ε/(11/6 - 1.5ε))
  // and is 0 at ε = 5/9.
  const double n = 30;
  EXPECT_LT(kPaper.confidence(0.10, n), kPaper.confidence(0.20, n));
  EXPECT_GT(kPaper.confidence(0.22, n), kPaper.confidence(0.40, n));
  EXPECT_GT(kPaper.confidence(0.40, n), kPaper.confidence(0.55, n));
  EXPECT_LT(kPaper.confidence(0.56, n), kPaper.confidence(0.80, n));
  EXPECT_LT(kPaper.confidence(0.80, n), kPaper.confidence(1.00, n));
  // The peak: c(0.211) is above its neighbours 0.19 and 0.23.
  EXPECT_GT(kPaper.confidence(0.211, n), kPaper.confidence(0.19, n));
  EXPECT_GT(kPaper.confidence(0.211, n), kPaper.confidence(0.23, n));
}

// --- Inverses -----------------------------------------------------------------------------------

TEST(ConfidenceInverse, SamplesForMatchesClosedForms) {
  for (double epsilon : {0.05, 0.2, 0.5, 0.9}) {
    for (double c : {0.3, 0.5, 0.8}) {
      // paper: the appendix's t(ε, δ) with δ read as the confidence c.
      const double l = std::log(1.5 * (1.0 - epsilon) + 1.0 / 3.0);
      const double paper = std::log(1.0 / (1.25 * (1.0 - c) - 1.0 / 6.0)) / (epsilon * l * l);
      ASSERT_TRUE(kPaper.samples_for(epsilon, c).has_value());
      EXPECT_NEAR(*kPaper.samples_for(epsilon, c), paper, 1e-9 * paper);
      // logistic: σ = (c + 1/2)/1.5, N = logit(σ)/k_l = ln((c + 1/2)/(1 - c))/k_l.
      const double rate = epsilon * std::log(1.0 / ((2.0 / 3.0) * (1.0 - epsilon)) + 0.5);
      const double logistic = std::log((c + 0.5) / (1.0 - c)) / rate;
      EXPECT_NEAR(*kLogistic.samples_for(epsilon, c), logistic, 1e-9 * logistic);
      // hoeffding: N = 2 ln(2k/(1 - c))/ε².
      for (int k : {2, 5}) {
        const double hoeffding = 2.0 * std::log(2.0 * k / (1.0 - c)) / (epsilon * epsilon);
        EXPECT_NEAR(*kHoeffding.samples_for(epsilon, c, k), hoeffding, 1e-9 * hoeffding);
      }
    }
  }
}

TEST(ConfidenceInverse, RoundTripAndSmallestWholeN) {
  for (const ConfidenceModel& model : kAll) {
    for (int k : {2, 3, 8}) {
      for (double epsilon : {0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0}) {
        for (double required : {0.1, 0.3, 0.5, 0.7, 0.85, 0.9, 0.95, 0.99}) {
          const std::optional<double> real = model.samples_for(epsilon, required, k);
          const std::optional<std::uint64_t> whole = model.samples_needed(epsilon, required, k);
          ASSERT_EQ(real.has_value(), whole.has_value()) << model.name();
          if (!real) continue;
          const std::string where = std::string(model.name()) + " k=" + std::to_string(k) +
                                    " eps=" + std::to_string(epsilon) + " c=" + std::to_string(required);
          // c(ε, N(ε, c)) = c where c is continuous and N > 0 (logistic at ε = 1 jumps at 0).
          if (*real > 0.0 && !(model == kLogistic && epsilon == 1.0)) {
            EXPECT_GE(model.confidence(epsilon, *real, k), required) << where;
            if (model != kCalibrated || *real > 1.0) {
              EXPECT_NEAR(model.confidence(epsilon, *real, k), required, 1e-9) << where;
            }
            EXPECT_LT(model.confidence(epsilon, *real * (1 - 1e-9), k), required) << where;
          }
          // Smallest whole N: c(N) >= C > c(N - 1).
          EXPECT_GE(model.confidence(epsilon, static_cast<double>(*whole), k), required) << where;
          if (*whole > 0) {
            EXPECT_LT(model.confidence(epsilon, static_cast<double>(*whole - 1), k), required) << where;
          }
        }
      }
    }
  }
}

TEST(ConfidenceInverse, DesignThresholds) {
  // docs/ALGORITHMS.md §4: ε = 0.2, c_req = 0.9. logistic: ln(1.4/0.1)/(0.2 ln 2.375) = 15.26 -> 16;
  // hoeffding (k = 2): 2 ln 40/0.04 = 184.4 -> 185; paper: 0.9 > 13/15, never.
  EXPECT_EQ(kLogistic.samples_needed(0.2, 0.9), 16u);
  EXPECT_EQ(kHoeffding.samples_needed(0.2, 0.9, 2), 185u);
  EXPECT_EQ(kPaper.samples_needed(0.2, 0.9), std::nullopt);
}

TEST(ConfidenceInverse, EpsilonForIsTheSmallestEpsilon) {
  for (const ConfidenceModel& model : kAll) {
    for (int k : {2, 4}) {
      for (double n : {3.0, 20.0, 150.0}) {
        for (double required : {0.1, 0.3, 0.6, 0.8}) {
          const std::optional<double> epsilon = model.epsilon_for(required, n, k);
          const bool reachable = model.confidence(1.0, n, k) >= required ||
                                 (model == kPaper && model.confidence(0.211, n, k) >= required);
          ASSERT_EQ(epsilon.has_value(), reachable) << model.name() << " N=" << n << " c=" << required;
          if (!epsilon) continue;
          EXPECT_GE(model.confidence(*epsilon, n, k), required - 1e-12) << model.name();
          // Nothing smaller reaches it: scan a fine grid below.
          for (double e = 0.001; e < *epsilon * (1 - 1e-9); e += 0.001) {
            ASSERT_LT(model.confidence(e, n, k), required) << model.name() << " N=" << n << " eps=" << e;
          }
        }
      }
    }
  }
  // paper: a confidence its first branch reaches gives ε < 5/9, one only the second reaches ε > 5/9.
  EXPECT_LT(*kPaper.epsilon_for(0.3, 50), 0.211);
  const double high = kPaper.confidence(0.211, 50) + 0.05;
  ASSERT_TRUE(kPaper.epsilon_for(high, 50).has_value());
  EXPECT_GT(*kPaper.epsilon_for(high, 50), 5.0 / 9.0);
}

TEST(ConfidenceInverse, UnreachableConfidence) {
  // paper never reaches 13/15 or more.
  EXPECT_EQ(kPaper.samples_for(0.2, 13.0 / 15.0), std::nullopt);
  EXPECT_EQ(kPaper.samples_needed(0.9, 0.87), std::nullopt);
  EXPECT_TRUE(kPaper.samples_needed(0.9, 0.86).has_value());
  EXPECT_EQ(kPaper.samples_needed(5.0 / 9.0, 0.5), std::nullopt);  // k_p = 0
  EXPECT_EQ(kPaper.epsilon_for(0.9, 1000), std::nullopt);
  // hoeffding and logistic (ε < 1) approach 1 but never reach it.
  EXPECT_EQ(kHoeffding.samples_needed(0.2, 1.0), std::nullopt);
  EXPECT_EQ(kLogistic.samples_needed(0.2, 1.0), std::nullopt);
  EXPECT_EQ(kLogistic.samples_needed(1.0, 1.0), 1u);
  // Anything reaches confidence 0 at once, and the models' floors at N = 0.
  for (const ConfidenceModel& model : kAll) EXPECT_EQ(model.samples_needed(0.3, 0.0), 0u);
  EXPECT_EQ(kLogistic.samples_needed(0.3, 0.25), 0u);
  EXPECT_EQ(kPaper.samples_needed(0.3, 1.0 / 15.0 - 1e-12), 0u);
}

// --- Validation and names -------------------------------------------------------------------

std::string invalid_message(const std::function<void()>& call) {
  try {
    call();
  } catch (const InvalidArgument& error) {
    return error.what();
  }
  return "(no InvalidArgument)";
}

TEST(ConfidenceArguments, InvalidArgumentsNameTheField) {
  for (const ConfidenceModel& model : kAll) {
    EXPECT_THAT(invalid_message([&] { model.confidence(0.0, 5); }), HasSubstr("epsilon = 0"));
    EXPECT_THAT(invalid_message([&] { model.confidence(1.5, 5); }), HasSubstr("epsilon = 1.5"));
    EXPECT_THAT(invalid_message([&] { model.confidence(std::nan(""), 5); }), HasSubstr("epsilon"));
    EXPECT_THAT(invalid_message([&] { model.confidence(0.2, -1); }), HasSubstr("samples = -1"));
    EXPECT_THAT(invalid_message([&] { model.confidence(0.2, INFINITY); }), HasSubstr("samples"));
    EXPECT_THAT(invalid_message([&] { model.confidence(0.2, 5, 0); }), HasSubstr("outcomes = 0"));
    EXPECT_THAT(invalid_message([&] { model.samples_needed(0.2, 1.5); }), HasSubstr("confidence = 1.5"));
    EXPECT_THAT(invalid_message([&] { model.samples_for(0.2, -0.1); }), HasSubstr("confidence = -0.1"));
    EXPECT_THAT(invalid_message([&] { model.epsilon_for(2.0, 5); }), HasSubstr("confidence = 2"));
    EXPECT_THAT(invalid_message([&] { model.samples_for(0.0, 0.5); }), HasSubstr("epsilon = 0"));
  }
  EXPECT_THAT(invalid_message([] { kCalibrated.confidence(0.2, 5, 17); }), HasSubstr("outcomes = 17"));
  EXPECT_NO_THROW(kCalibrated.confidence(0.2, 5, 16));
}

TEST(ConfidenceArguments, NamesRoundTrip) {
  ASSERT_EQ(ConfidenceModel::names().size(), 4u);
  for (const std::string& name : ConfidenceModel::names()) {
    EXPECT_EQ(ConfidenceModel::from_name(name).name(), name);
  }
  EXPECT_EQ(ConfidenceModel::from_name("hoeffding"), kHoeffding);
  EXPECT_THAT(invalid_message([] { ConfidenceModel::from_name("bayes"); }),
              HasSubstr("model = bayes is invalid: expected one of paper, logistic, hoeffding, calibrated"));
  EXPECT_EQ(ConfidenceModel().kind(), ConfidenceModel::Kind::kLogistic);
}

// --- The command line ---------------------------------------------------------------------------

using CliResult = testing_cli::CliRun;
using testing_cli::run_cli;

TEST(ConfidenceCli, SamplesJsonShape) {
  const CliResult result = run_cli("confidence --model logistic --epsilon 0.2 --samples 5 --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json.size(), 5u);
  EXPECT_EQ(json.at("model"), "logistic");
  EXPECT_DOUBLE_EQ(json.at("epsilon").get<double>(), 0.2);
  EXPECT_EQ(json.at("samples").get<int>(), 5);
  EXPECT_EQ(json.at("outcomes").get<int>(), 2);
  EXPECT_NEAR(json.at("confidence").get<double>(), 5.0 / 9.0, 1e-12);

  const CliResult hoeffding = run_cli("confidence --model hoeffding --epsilon 0.2 --samples 200 --outcomes 3 --json");
  ASSERT_EQ(hoeffding.exit_code, 0) << hoeffding.err;
  EXPECT_NEAR(nlohmann::json::parse(hoeffding.out).at("confidence").get<double>(), 1.0 - 6.0 * std::exp(-4.0), 1e-12);
}

TEST(ConfidenceCli, SamplesNeededJsonShape) {
  const CliResult result = run_cli("confidence --model logistic --epsilon 0.2 --confidence 0.9 --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json.at("model"), "logistic");
  EXPECT_DOUBLE_EQ(json.at("confidence").get<double>(), 0.9);
  EXPECT_EQ(json.at("samples_needed").get<int>(), 16);
  // Never reached: null.
  const CliResult never = run_cli("confidence --model paper --epsilon 0.2 --confidence 0.9 --json");
  ASSERT_EQ(never.exit_code, 0) << never.err;
  EXPECT_TRUE(nlohmann::json::parse(never.out).at("samples_needed").is_null());
}

TEST(ConfidenceCli, ReadableLine) {
  const CliResult result = run_cli("confidence --model paper --epsilon 0.2 --samples 20");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("0.481"));
  EXPECT_EQ(std::count(result.out.begin(), result.out.end(), '\n'), 1);
}

TEST(ConfidenceCli, BadInputExitsTwoWithOneLineAndNoStdout) {
  const struct {
    const char* arguments;
    const char* message;
  } cases[] = {
      {"confidence --model bayes --epsilon 0.2 --samples 5", "--model = bayes is invalid: expected one of paper, logistic, hoeffding, calibrated"},
      {"confidence --model paper --epsilon 0 --samples 5", "--epsilon = 0 is invalid: expected a number in (0, 1]"},
      {"confidence --model paper --epsilon 1.5 --samples 5", "--epsilon = 1.5"},
      {"confidence --model paper --epsilon abc --samples 5", "--epsilon = abc"},
      {"confidence --model paper --epsilon 0.2 --confidence 1.2", "--confidence = 1.2 is invalid: expected a number in [0, 1]"},
      {"confidence --model paper --epsilon 0.2 --samples -3", "--samples = -3 is invalid: expected a finite number >= 0"},
      {"confidence --model paper --epsilon 0.2 --samples many", "--samples = many"},
      {"confidence --model paper --epsilon 0.2 --samples 5 --outcomes 0", "--outcomes = 0"},
      {"confidence --model paper --epsilon 0.2", "neither given"},
      {"confidence --model paper --epsilon 0.2 --samples 5 --confidence 0.5", "both given"},
      {"confidence --model calibrated --epsilon 0.2 --samples 5 --outcomes 40", "outcomes = 40"},
  };
  for (const auto& c : cases) {
    const CliResult result = run_cli(c.arguments);
    EXPECT_EQ(result.exit_code, 2) << c.arguments;
    EXPECT_EQ(result.out, "") << c.arguments;
    EXPECT_THAT(result.err, HasSubstr(c.message)) << c.arguments;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << c.arguments << ": " << result.err;
  }
}

}  // namespace
}  // namespace aags
