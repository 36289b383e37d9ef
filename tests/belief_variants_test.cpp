// Tests of the belief-function variants (include/aags/dist2belief.hpp: ConfidenceOutcomes,
// BeliefMode, BeliefRules, released_accuracy; AAGS's released_merge; docs/PLANNERS.md,
// docs/CONFIDENCE.md, docs/ALGORITHMS.md §3-4 variant notes).
//
// Independent truth: belief functions computed by hand from the rules as documented (the
// confidence formulas are re-evaluated here, the logistic inverse by a few-line bisection of
// its own), the released accuracy fit by a few-line reference loop, and random sample streams
// (fixed seeds) for the monotonicity property.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/error.hpp"
#include "aags/planners/aags.hpp"
#include "aags/rng.hpp"
#include "cli_runner.hpp"
#include "test_models.hpp"
#include "paper_rules.hpp"

namespace aags {
namespace {

using Counts = std::vector<std::uint64_t>;
using Kind = ConfidenceModel::Kind;

FocalSet set_of(std::initializer_list<int> outcomes) {
  FocalSet set{};
  for (int i : outcomes) set.outcomes |= OutcomeMask{1} << i;
  return set;
}

Dist2BeliefOptions options_with(double epsilon, int k_max = 12) {
  Dist2BeliefOptions options;
  options.epsilon = epsilon;
  options.k_max = k_max;
  return options;
}

BeliefRules rules_with(ConfidenceOutcomes outcomes, BeliefMode mode = BeliefMode::kFixedEpsilon) {
  BeliefRules rules;
  rules.outcomes = outcomes;
  rules.mode = mode;
  return rules;
}

// Logistic c = 1.5·σ(k_l(ε)·N) - 0.5, k_l(ε) = ε·ln(1/((2/3)(1-ε)) + 1/2) (docs/CONFIDENCE.md).
double logistic(double epsilon, double n) {
  const double rate = epsilon * std::log(1.0 / ((2.0 / 3.0) * (1.0 - epsilon)) + 0.5);
  return 1.5 / (1.0 + std::exp(-rate * n)) - 0.5;
}
// Its inverse in ε by plain bisection (c rises in ε).
double logistic_epsilon(double c, double n) {
  double low = 0.0, high = 1.0 - 1e-15;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    (logistic(mid, n) >= c ? high : low) = mid;
  }
  return high;
}

// ---- 1. monotone confidence ---------------------------------------------------------------

// A random outcome stream: true outcome count K in 1..max_k, probabilities from normalised
// exponentials raised to a random power (uneven distributions common); outcomes enter the
// count vector in order of first appearance, as AAGS records them.
struct Stream {
  Rng rng;
  std::vector<double> p;
  std::vector<int> slot;  // outcome -> index in counts, -1 unseen
  Counts counts;
  Stream(std::uint64_t seed, int max_k) : rng(seed) {
    const int k = 1 + static_cast<int>(rng.integer(static_cast<std::uint64_t>(max_k)));
    const double power = 0.2 + 3.0 * rng.uniform();
    p.resize(static_cast<std::size_t>(k));
    double sum = 0.0;
    for (double& w : p) sum += (w = std::pow(rng.exponential(), power));
    for (double& w : p) w /= sum;
    slot.assign(p.size(), -1);
  }
  void sample() {
    double u = rng.uniform();
    std::size_t i = 0;
    while (i + 1 < p.size() && u >= p[i]) u -= p[i++];
    if (slot[i] < 0) {
      slot[i] = static_cast<int>(counts.size());
      counts.push_back(0);
    }
    ++counts[static_cast<std::size_t>(slot[i])];
  }
};

TEST(MonotoneConfidence, TheConfidenceUsedNeverFallsOnRandomSampleStreams) {
  // Every model, every rule that claims monotonicity, both belief modes; K up to 14 > K_max
  // = 12 so that merged edges are included. Under fixed_confidence the interval half-width
  // must also never grow.
  for (Kind kind : {Kind::kPaper, Kind::kLogistic, Kind::kHoeffding, Kind::kCalibrated}) {
    for (ConfidenceOutcomes rule : {ConfidenceOutcomes::kTwo, ConfidenceOutcomes::kKMax}) {
      for (BeliefMode mode : {BeliefMode::kFixedEpsilon, BeliefMode::kFixedConfidence}) {
        const Dist2Belief memo(options_with(0.2), ConfidenceModel(kind), std::nullopt, rules_with(rule, mode));
        for (std::uint64_t seed = 1; seed <= 12; ++seed) {
          Stream stream(derive_seed(2027, {seed, static_cast<std::uint64_t>(kind)}), 14);
          stream.sample();
          BeliefParameters previous = memo.parameters_for(stream.counts);
          for (int n = 2; n <= 160; ++n) {
            stream.sample();
            const BeliefParameters now = memo.parameters_for(stream.counts);
            ASSERT_GE(now.confidence, previous.confidence)
                << ConfidenceModel(kind).name() << " " << confidence_outcomes_names()[static_cast<int>(rule)] << " "
                << belief_mode_names()[static_cast<int>(mode)] << " seed " << seed << " N " << n
                << " outcomes " << stream.counts.size();
            ASSERT_LE(now.half_width, previous.half_width) << "N " << n;
            previous = now;
          }
        }
      }
    }
  }
}

TEST(MonotoneConfidence, KFreeModelsGiveTheSameConfidenceUnderEveryRule) {
  // paper and logistic ignore k: the three rules must agree exactly (so configs using them
  // keep their records).
  for (Kind kind : {Kind::kPaper, Kind::kLogistic}) {
    const Dist2Belief two(options_with(0.2), ConfidenceModel(kind), std::nullopt, rules_with(ConfidenceOutcomes::kTwo));
    const Dist2Belief kmax(options_with(0.2), ConfidenceModel(kind), std::nullopt, rules_with(ConfidenceOutcomes::kKMax));
    const Dist2Belief observed(options_with(0.2), ConfidenceModel(kind), std::nullopt,
                               rules_with(ConfidenceOutcomes::kObserved));
    for (const Counts& counts : {Counts{1}, Counts{1, 1, 1}, Counts{5, 2, 1, 1}, Counts{3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3}}) {
      EXPECT_EQ(two.confidence_for(counts), observed.confidence_for(counts));
      EXPECT_EQ(kmax.confidence_for(counts), observed.confidence_for(counts));
    }
  }
  const Dist2Belief logistic_memo(options_with(0.2), ConfidenceModel(Kind::kLogistic));
  EXPECT_NEAR(logistic_memo.confidence_for(Counts{1}), logistic(0.2, 1), 1e-15);
  EXPECT_NEAR(logistic_memo.confidence_for(Counts{1}), 0.3147, 5e-5);  // the issue's N = 1 value
}

TEST(MonotoneConfidence, ObservedRuleFallsAlongKEqualsNForCalibrated) {
  // Every sample a new outcome (k = N, the root edges of sailing): the observed rule gives
  // the calibrated c(0.2, N, N) = 0.189, 0.284, 0.107, 0.064, 0.051, 0.047 for N = 1..6
  // (k_eff = max(k, 2)): it falls. The default rule (k = 2) rises.
  const Dist2Belief observed(options_with(0.2), ConfidenceModel(Kind::kCalibrated), std::nullopt,
                             rules_with(ConfidenceOutcomes::kObserved));
  const Dist2Belief two(options_with(0.2), ConfidenceModel(Kind::kCalibrated));
  const std::vector<double> expected{0.189, 0.284, 0.107, 0.064, 0.051, 0.047};
  Counts counts;
  double previous_two = 0.0;
  for (std::size_t n = 1; n <= expected.size(); ++n) {
    counts.push_back(1);
    EXPECT_NEAR(observed.confidence_for(counts), expected[n - 1], 1.5e-3) << "N = k = " << n;
    const double c_two = two.confidence_for(counts);
    EXPECT_EQ(c_two, ConfidenceModel(Kind::kCalibrated).confidence(0.2, static_cast<double>(n), 2));
    EXPECT_GT(c_two, previous_two);
    previous_two = c_two;
  }
  EXPECT_LT(observed.confidence_for(Counts{1, 1, 1}), observed.confidence_for(Counts{1, 1}));
}

TEST(MonotoneConfidence, TheCalibratedTableIsMonotoneInNAtEveryKAndEpsilon) {
  // The shipped table after its isotonic fit, Monte-Carlo noise included, and the
  // interpolated lookup at every whole N to 3000 (beyond the grid's 1000).
  const ConfidenceModel model(Kind::kCalibrated);
  for (int k = 2; k <= 16; ++k) {
    for (double epsilon : {0.01, 0.05, 0.1, 0.2, 0.35, 0.5, 0.77, 1.0}) {
      double previous = 0.0;
      for (int n = 0; n <= 3000; ++n) {
        const double c = model.confidence(epsilon, n, k);
        ASSERT_GE(c, previous) << "k " << k << " eps " << epsilon << " N " << n;
        previous = c;
      }
    }
  }
}

TEST(MonotoneConfidence, KnownUsesTheSameKRuleAsTheBeliefFunctions) {
  // A one-step model whose action has many outcomes: "known" needs N(ε, c_req, k_rule).
  const ConfidenceModel hoeffding(Kind::kHoeffding);
  EXPECT_EQ(confidence_outcomes_for(ConfidenceOutcomes::kTwo, 7, 12), 2);
  EXPECT_EQ(confidence_outcomes_for(ConfidenceOutcomes::kKMax, 7, 12), 12);
  EXPECT_EQ(confidence_outcomes_for(ConfidenceOutcomes::kObserved, 7, 12), 7);
  EXPECT_EQ(confidence_outcomes_for(ConfidenceOutcomes::kObserved, 14, 12), 12);
  // hoeffding, ε = 1, c_req = 0.9: 1 - 2k·e^{-N/2} >= 0.9 ⇔ N >= 2 ln(20k): k = 2 → 7.38 → 8.
  EXPECT_EQ(hoeffding.samples_needed(1.0, 0.9, 2).value(), 8u);
  // One action with six equally likely terminal outcomes: the search samples it until it is
  // known, then only draws from its empirical distribution (no model call), so the number of
  // model calls is exactly N(ε, c_req, k_rule(k)) with k the outcomes seen by then.
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(7);
  table[0].resize(1);
  for (int i = 0; i < 6; ++i) table[0][0].push_back({1.0 / 6.0, 1 + i, 0.1 * i, true});
  const testing::TabularModel model(table, {0.0, 1.0});
  for (const char* rule : {"two", "k_max", "observed"}) {
    AagsConfig c = testing::paper_rules();
    c.confidence_model = "hoeffding";
    c.confidence_outcomes = rule;
    c.epsilon = 1.0;
    c.budget = 1000;
    c.horizon = 1;
    c.max_idle_trajectories = 5;
    AagsPlanner planner(model, c);
    const Decision d = planner.plan(0);
    const EdgeId edge = planner.graph().edge_id(0, 0);
    const int seen = static_cast<int>(planner.graph().edge(edge).successors.size());
    const int k_rule = confidence_outcomes_for(confidence_outcomes_from_name(rule, "rule"), seen, 12);
    EXPECT_EQ(d.samples, hoeffding.samples_needed(1.0, 0.9, k_rule).value()) << rule << ", seen " << seen;
    EXPECT_TRUE(planner.known(edge)) << rule;
  }
  EXPECT_EQ(hoeffding.samples_needed(1.0, 0.9, 12).value(), 11u);  // 2 ln 240 = 10.96
}

// ---- 2. belief: fixed_confidence ---------------------------------------------------------------

TEST(FixedConfidence, HandComputedBeliefFunctionsForSixteenSamples) {
  const double c_req = 0.9;
  // logistic, N = 16: c(ε, 16) = 0.9 at ε* (bisection above); ε* < 0.2 since c(0.2, 16) = 0.911.
  const double eps16 = logistic_epsilon(c_req, 16);
  ASSERT_GT(eps16, 0.15);
  ASSERT_LT(eps16, 0.2);
  Dist2Belief fixed_conf(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt,
                         rules_with(ConfidenceOutcomes::kTwo, BeliefMode::kFixedConfidence));
  Dist2Belief fixed_eps(options_with(0.2), ConfidenceModel(Kind::kLogistic));
  {
    // {16}: one outcome, no discount: {ω}: 1 - ε*/2, frame ε*/2.
    const BeliefFunction& b = fixed_conf(Counts{16});
    EXPECT_NEAR(b.mass().mass_of(set_of({0})), 1.0 - eps16 / 2, 1e-12);
    EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), eps16 / 2, 1e-12);
    // fixed_epsilon: {ω}: c·0.9, frame 1 - 0.9c with c = c(0.2, 16) = 0.9114.
    const double c = logistic(0.2, 16);
    EXPECT_NEAR(c, 0.9114, 1e-4);
    const BeliefFunction& e = fixed_eps(Counts{16});
    EXPECT_NEAR(e.mass().mass_of(set_of({0})), 0.9 * c, 1e-14);
    EXPECT_NEAR(e.mass().mass_of(e.mass().frame()), 1.0 - 0.9 * c, 1e-14);
  }
  {
    // {13, 3}: p = 0.8125, 0.1875; h = ε*/2 (unclipped): Bel_i = p_i - h, the pair 2h, no frame.
    const double h = eps16 / 2;
    const BeliefFunction& b = fixed_conf(Counts{13, 3});
    EXPECT_NEAR(b.mass().mass_of(set_of({0})), 0.8125 - h, 1e-12);
    EXPECT_NEAR(b.mass().mass_of(set_of({1})), 0.1875 - h, 1e-12);
    EXPECT_NEAR(b.mass().mass_of(set_of({0, 1})), 2 * h, 1e-12);
    EXPECT_EQ(b.mass().mass_of(b.mass().frame()), 0.0);
    // fixed_epsilon: h = 0.1, discounted by c: 0.7125c, 0.0875c, 0.2c, frame 1 - c.
    const double c = logistic(0.2, 16);
    const BeliefFunction& e = fixed_eps(Counts{13, 3});
    EXPECT_NEAR(e.mass().mass_of(set_of({0})), 0.7125 * c, 1e-14);
    EXPECT_NEAR(e.mass().mass_of(set_of({1})), 0.0875 * c, 1e-14);
    EXPECT_NEAR(e.mass().mass_of(set_of({0, 1})), 0.2 * c, 1e-14);
    EXPECT_NEAR(e.mass().mass_of(e.mass().frame()), 1.0 - c, 1e-14);
  }
}

TEST(FixedConfidence, BelowTheReachableNTheWidestIntervalIsDiscountedRelativeToCReq) {
  // calibrated, k = 2, N = 1: c(1, 1, 2) = 0.7480 (the table) < 0.9, no ε <= 1 reaches c_req:
  // ε = 1 (Bel_1 = 1/2) and the discount 0.7480/0.9.
  Dist2Belief memo(options_with(0.2), ConfidenceModel(Kind::kCalibrated), std::nullopt,
                   rules_with(ConfidenceOutcomes::kTwo, BeliefMode::kFixedConfidence));
  const BeliefParameters p = memo.parameters_for(Counts{1});
  EXPECT_EQ(p.half_width, 0.5);
  EXPECT_NEAR(p.confidence, 0.7480 / 0.9, 1e-4);
  const BeliefFunction& b = memo(Counts{1});
  EXPECT_NEAR(b.mass().mass_of(set_of({0})), 0.5 * p.confidence, 1e-14);
  EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 1.0 - 0.5 * p.confidence, 1e-14);
  // paper: c < 13/15 < 0.9 for every N: always ε = 1, discount c(1, N)/0.9 -> (13/15)/0.9.
  Dist2Belief paper(options_with(0.2), ConfidenceModel(Kind::kPaper), std::nullopt,
                    rules_with(ConfidenceOutcomes::kTwo, BeliefMode::kFixedConfidence));
  EXPECT_EQ(paper.parameters_for(Counts{100000}).half_width, 0.5);
  EXPECT_NEAR(paper.parameters_for(Counts{100000}).confidence, (13.0 / 15.0) / 0.9, 1e-9);
}

TEST(FixedConfidence, OneOutcomeFrameMassVanishesUnderFixedConfidenceButNotUnderFixedEpsilon) {
  for (Kind kind : {Kind::kLogistic, Kind::kHoeffding, Kind::kCalibrated}) {
    Dist2Belief fixed_conf(options_with(0.2), ConfidenceModel(kind), std::nullopt,
                           rules_with(ConfidenceOutcomes::kTwo, BeliefMode::kFixedConfidence));
    Dist2Belief fixed_eps(options_with(0.2), ConfidenceModel(kind));
    double previous = 1.0;
    for (std::uint64_t n : {10u, 100u, 1000u, 10000u, 100000u}) {
      const BeliefFunction& b = fixed_conf(Counts{n});
      const double frame = b.mass().mass_of(b.mass().frame());
      EXPECT_LE(frame, previous) << ConfidenceModel(kind).name() << " N " << n;
      previous = frame;
      // fixed_epsilon keeps at least ε/2 = 0.1 on the frame however large N.
      const BeliefFunction& e = fixed_eps(Counts{n});
      EXPECT_GE(e.mass().mass_of(e.mass().frame()), 0.1 - 1e-12) << ConfidenceModel(kind).name() << " N " << n;
    }
    EXPECT_LT(previous, 0.02) << ConfidenceModel(kind).name();  // N = 10^5
  }
  // logistic at large N: ε ≈ ln(14)/(N ln 2) (k_l(ε) ≈ ε ln 2 for small ε): frame ≈ 1.9e-4 at N = 10^4.
  Dist2Belief memo(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt,
                   rules_with(ConfidenceOutcomes::kTwo, BeliefMode::kFixedConfidence));
  const BeliefFunction& b = memo(Counts{10000});
  EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), std::log(14.0) / (10000 * std::log(2.0)) / 2, 2e-6);
}

TEST(FixedConfidence, MemoByCountVectorStillWorks) {
  Dist2Belief memo(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt,
                   rules_with(ConfidenceOutcomes::kTwo, BeliefMode::kFixedConfidence));
  const BeliefFunction& first = memo(Counts{13, 3});
  EXPECT_EQ(&memo(Counts{13, 3}), &first);
  EXPECT_NE(&memo(Counts{13, 4}), &first);
  EXPECT_EQ(memo.cache_size(), 2u);
}

// ---- 3. the released code's rules --------------------------------------------------------

// Reference of get_accuracy (ambiguity_toolbox.py) as documented in dist2belief.hpp.
double reference_released_accuracy(double c_req, double n) {
  const double numerator = -std::log(1.0 / (2.0 / 3.0 * (1.0 - c_req + 0.5)) - 1.0);
  double epsilon = 0.0, change = 1e300;
  while (std::abs(change) > 0.05) {
    const double l = std::log(1.0 / (2.0 / 3.0 * (1.0 - epsilon)) + 0.5);
    change = numerator / (n * l * l) - epsilon;
    epsilon += 0.05 * change;
  }
  return std::clamp(epsilon, 0.0, 1.0);
}

// ---- belief = imprecise_dirichlet (Walley 1996) ------------------------------------------
// Truth: the IDM's own formulas, lower/upper probability n_A/(N + s), (n_A + s)/(N + s) of an
// event A and lower/upper expectation (Σ n_i v_i + s·V_min or V_max)/(N + s).

BeliefRules idm_rules(double s) {
  BeliefRules rules = rules_with(ConfidenceOutcomes::kTwo, BeliefMode::kImpreciseDirichlet);
  rules.idm_strength = s;
  return rules;
}

TEST(ImpreciseDirichlet, BeliefPlausibilityAndExpectationsAreWalleysByHand) {
  Dist2Belief idm(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt, idm_rules(2.0));
  const BeliefFunction& b = idm(Counts{5, 3});  // N = 8, s = 2: N + s = 10
  EXPECT_NEAR(b.belief_of(0), 0.5, 1e-15);
  EXPECT_NEAR(b.plausibility_of(0), 0.7, 1e-15);
  EXPECT_NEAR(b.belief_of(1), 0.3, 1e-15);
  EXPECT_NEAR(b.plausibility_of(1), 0.5, 1e-15);
  EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 0.2, 1e-15);
  EXPECT_EQ(b.mass().focal_sets().size(), 3U);  // two singletons and the frame: no pair
  const std::vector<double> values{4.0, 1.0};
  // (5·4 + 3·1 + 2·(-10))/10 = 0.3 and (5·4 + 3·1 + 2·20)/10 = 6.3.
  EXPECT_NEAR(b.lower_expectation(values, -10.0), 0.3, 1e-13);
  EXPECT_NEAR(b.upper_expectation(values, 20.0), 6.3, 1e-13);
}

TEST(ImpreciseDirichlet, FrameMassIsSOverNPlusSForEveryKAndEveryConfidenceModel) {
  // Goal of consistency (docs/ALGORITHMS.md §10): the frame mass -> 0 as N -> ∞ whatever the
  // number of outcomes (k > K_max merged included) and the confidence model.
  Rng rng(2026);
  for (const std::string& name : ConfidenceModel::names()) {
    for (std::size_t k : {1U, 2U, 5U, 12U, 16U}) {
      Dist2Belief idm(options_with(0.2), ConfidenceModel::from_name(name), std::nullopt, idm_rules(1.5));
      double previous = 1.0;
      for (std::uint64_t n : {1U, 10U, 100U, 1000U, 100000U}) {
        Counts counts(k, 0);
        for (std::uint64_t i = 0; i < n + k; ++i) ++counts[i < k ? i : rng.integer(k)];  // every outcome seen
        const double total = static_cast<double>(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}));
        const BeliefFunction& b = idm(counts);
        const double frame = b.mass().mass_of(b.mass().frame());
        EXPECT_NEAR(frame, 1.5 / (total + 1.5), 1e-14) << name << " k " << k << " N " << total;
        EXPECT_LT(frame, previous);
        previous = frame;
        double masses = 0.0;
        for (double m : b.mass().masses()) masses += m;
        EXPECT_NEAR(masses, 1.0, 1e-12);
      }
      EXPECT_LT(previous, 2e-5) << name << " k " << k;
    }
  }
}

TEST(ImpreciseDirichlet, SureAndRiskyEdgesOfEqualNAreEquallyAmbiguous) {
  // No k = 1 artefact: under fixed_epsilon a sure edge keeps >= ε/2 on the frame at any N,
  // more than a two-outcome edge; the IDM gives both s/(N + s).
  Dist2Belief idm(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt, idm_rules(2.0));
  const BeliefFunction& sure = idm(Counts{16});
  const double sure_frame = sure.mass().mass_of(sure.mass().frame());
  const BeliefFunction& risky = idm(Counts{13, 3});
  EXPECT_DOUBLE_EQ(sure_frame, risky.mass().mass_of(risky.mass().frame()));
  EXPECT_NEAR(sure_frame, 2.0 / 18.0, 1e-15);
}

TEST(ImpreciseDirichlet, BadStrengthAndReleasedRulesAreRefused) {
  BeliefRules rules = idm_rules(0.0);
  EXPECT_THROW(rules.validate(), InvalidArgument);
  rules = idm_rules(2.0);
  rules.released_frame = true;
  EXPECT_THROW(rules.validate(), InvalidArgument);
  EXPECT_THROW(AagsConfig::from_json(nlohmann::json{{"belief", "imprecise_dirichlet"}, {"idm_strength", -1}}),
               InvalidArgument);
}

TEST(ReleasedRules, AccuracyFitIsZeroAtTheDefaultConfidenceAndFollowsTheReleasedLoop) {
  // c_req = 0.9: numerator -ln(1.5) < 0, the fit goes negative and is clamped to 0.
  for (double n : {1.0, 2.0, 5.0, 17.0, 500.0}) EXPECT_EQ(released_accuracy(0.9, n), 0.0) << n;
  // c_req = 0.5: numerator ln 2 > 0.
  for (double n : {1.0, 2.0, 3.0, 7.0, 20.0, 100.0}) {
    EXPECT_DOUBLE_EQ(released_accuracy(0.5, n), reference_released_accuracy(0.5, n)) << n;
    EXPECT_GT(released_accuracy(0.5, n), 0.0) << n;
  }
  EXPECT_THROW((void)released_accuracy(0.9, 0.0), InvalidArgument);
}

TEST(ReleasedRules, ReleasedFrameByHand) {
  BeliefRules rules;
  rules.released_frame = true;
  Dist2Belief memo(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt, rules);
  {
    // {16}: the singleton gets c = c(0.2, 16), the frame 1 - c; no ε/2.
    const double c = logistic(0.2, 16);
    const BeliefFunction& b = memo(Counts{16});
    EXPECT_NEAR(b.mass().mass_of(set_of({0})), c, 1e-14);
    EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 1.0 - c, 1e-14);
  }
  {
    // {13, 3}, h = 0.1: Bel = 0.7125, 0.0875; pair x = 0.2 times 1 - 0.9; frame 0.9;
    // total S = 0.8 + 0.02 + 0.9 = 1.72 > 1: everything divided by 1.72.
    const BeliefFunction& b = memo(Counts{13, 3});
    EXPECT_NEAR(b.mass().mass_of(set_of({0})), 0.7125 / 1.72, 1e-14);
    EXPECT_NEAR(b.mass().mass_of(set_of({1})), 0.0875 / 1.72, 1e-14);
    EXPECT_NEAR(b.mass().mass_of(set_of({0, 1})), 0.02 / 1.72, 1e-14);
    EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 0.9 / 1.72, 1e-14);
    EXPECT_NEAR(b.mass().total_mass(), 1.0, 1e-14);
    // Its lower expectation with values 10, 2 and V_min = -5.
    const std::vector<double> v{10.0, 2.0};
    EXPECT_NEAR(b.lower_expectation(v, -5.0), (0.7125 * 10 + 0.0875 * 2 + 0.02 * 2 + 0.9 * -5) / 1.72, 1e-12);
  }
}

TEST(ReleasedRules, ReleasedIntervalsByHand) {
  {
    // Both rules at c_req = 0.9: ε_r = 0, so Bel = Pl = p, no sets; frame 0.9, S = 1.9.
    BeliefRules rules;
    rules.released_frame = true;
    rules.released_intervals = true;
    Dist2Belief memo(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt, rules);
    const BeliefFunction& b = memo(Counts{13, 3});
    EXPECT_NEAR(b.mass().mass_of(set_of({0})), 0.8125 / 1.9, 1e-14);
    EXPECT_NEAR(b.mass().mass_of(set_of({1})), 0.1875 / 1.9, 1e-14);
    EXPECT_EQ(b.mass().mass_of(set_of({0, 1})), 0.0);
    EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 0.9 / 1.9, 1e-14);
    // Four outcomes (the iterative solver; B = 0 up to the rounding of 1 - Σ p_i): the
    // singletons and the frame hold all the mass, sets at most rounding noise.
    const BeliefFunction& four = memo(Counts{4, 3, 2, 1});
    for (std::size_t f = 0; f < four.mass().size(); ++f) {
      const FocalSet set = four.mass().focal_sets()[f];
      if (set != four.mass().frame() && std::popcount(set.outcomes) >= 2) {
        EXPECT_LT(std::abs(four.mass().masses()[f]), 1e-15);
      }
    }
    EXPECT_NEAR(four.mass().mass_of(set_of({0})), 0.4 / 1.9, 1e-14);
    EXPECT_NEAR(four.mass().mass_of(set_of({3})), 0.1 / 1.9, 1e-14);
    EXPECT_NEAR(four.mass().mass_of(four.mass().frame()), 0.9 / 1.9, 1e-14);
  }
  {
    // released_intervals alone at c_req = 0.5 (ε_r > 0), standard discount by c(0.2, N).
    BeliefRules rules;
    rules.released_intervals = true;
    rules.required_confidence = 0.5;
    Dist2Belief memo(options_with(0.2), ConfidenceModel(Kind::kLogistic), std::nullopt, rules);
    const double er = reference_released_accuracy(0.5, 16);
    ASSERT_GT(er, 0.0);
    ASSERT_LT(er, 0.1875);
    const double c = logistic(0.2, 16);
    const BeliefFunction& b = memo(Counts{13, 3});
    EXPECT_NEAR(b.mass().mass_of(set_of({0})), c * (0.8125 - er), 1e-12);
    EXPECT_NEAR(b.mass().mass_of(set_of({1})), c * (0.1875 - er), 1e-12);
    EXPECT_NEAR(b.mass().mass_of(set_of({0, 1})), c * 2 * er, 1e-12);
    EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 1.0 - c, 1e-12);
  }
}

TEST(ReleasedRules, FixedConfidenceDoesNotCombineWithTheReleasedRules) {
  AagsConfig c = testing::paper_rules();
  c.belief = "fixed_confidence";
  c.released_frame = true;
  try {
    c.validate();
    FAIL() << "no InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("belief"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("released_frame"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AagsConfig::from_json(nlohmann::json::parse(R"({"confidence_outcomes": "kmax"})")), InvalidArgument);
  EXPECT_THROW(AagsConfig::from_json(nlohmann::json::parse(R"({"belief": "fixed"})")), InvalidArgument);
}

// released_merge: a one-step model whose single action has 12 terminal outcomes (rewards
// below), so that k >= K_max - 1 = 11 and the outcomes are binned into 11 bins by value.
TEST(ReleasedRules, ReleasedMergeBinsOutcomesByValue) {
  const std::vector<double> rewards{0.0, 0.05, 0.1, 0.12, 0.3, 0.31, 0.5, 0.55, 0.7, 0.9, 0.95, 1.0};
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(13);
  table[0].resize(1);
  for (int i = 0; i < 12; ++i) table[0][0].push_back({1.0 / 12.0, 1 + i, rewards[static_cast<std::size_t>(i)], true});
  const testing::TabularModel model(table, {0.0, 1.0});
  AagsConfig c = testing::paper_rules();
  c.released_merge = true;
  c.budget = 300;
  c.horizon = 1;
  c.max_idle_trajectories = 1000;
  c.confidence = 0.999;  // never known within the budget
  AagsPlanner planner(model, c);
  planner.plan(0);
  const Edge& e = planner.graph().edge(planner.graph().edge_id(0, 0));
  ASSERT_EQ(e.successors.size(), 12u);
  // Reference binning (the rule as documented): width (1 - 0)/10, bin floor(v/0.1).
  std::vector<std::uint64_t> bin_count(11, 0);
  std::vector<double> bin_sum(11, 0.0);
  for (const Successor& s : e.successors) {
    const auto bin = std::min<std::size_t>(10, static_cast<std::size_t>(std::floor((s.mean_reward - 0.0) / 0.1)));
    bin_count[bin] += s.count;
    bin_sum[bin] += static_cast<double>(s.count) * s.mean_reward;
  }
  std::vector<double> bin_value(11, 0.0);  // empty bins: value 0
  for (std::size_t b = 0; b < 11; ++b) {
    if (bin_count[b] > 0) bin_value[b] = bin_sum[b] / static_cast<double>(bin_count[b]);
  }
  // Some bins are empty ([0.4, 0.5), [0.7, 0.9)) and some hold two outcomes (0 and 0.05).
  EXPECT_EQ(bin_count[4], 0u);
  EXPECT_EQ(bin_count[7], 0u);
  const BeliefFunction expected = dist2belief(bin_count, c.dist2belief_options(), logistic(0.2, static_cast<double>(e.count)));
  const double v_min = 0.0, v_max = 1.0 / (1.0 - c.gamma);
  const Interval q = planner.edge_bounds(planner.graph().edge_id(0, 0));
  EXPECT_NEAR(q.lower, expected.mass().lower_expectation(bin_value, v_min), 1e-12);
  EXPECT_NEAR(q.upper, expected.mass().upper_expectation(bin_value, v_max), 1e-12);
  // Without the rule, K_max merging of the 12 outcomes (the two least frequent merged) differs.
  AagsConfig standard = c;
  standard.released_merge = false;
  AagsPlanner other(model, standard);
  other.plan(0);
  const Interval q_standard = other.edge_bounds(other.graph().edge_id(0, 0));
  EXPECT_NE(q_standard.upper, q.upper);
}

// ---- the issue's "must hold" --------------------------------------------------------------

TEST(MonotoneConfidence, CalibratedRobustAagsOnSailingDoesNotGiveTheThirdSampleToOneAction) {
  // With the observed rule the calibrated confidence of a root edge falls at its 3rd sample
  // and argmax-Q⁺ then gives it the remaining trajectories (root counts like (2, 2, 6)); with
  // the default rule the confidence never falls. Checked here on the tabular stand-in: a root
  // whose three actions each have many distinct terminal outcomes (every sample new, k = N).
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(1 + 3 * 40);
  table[0].resize(3);
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < 40; ++i) {
      table[0][static_cast<std::size_t>(a)].push_back({1.0 / 40, 1 + 40 * a + i, 0.3 + 0.1 * a + 0.001 * i, true});
    }
  }
  const testing::TabularModel model(table, {0.0, 1.0});
  auto root_counts = [&](const char* rule) {
    AagsConfig c = testing::paper_rules();
    c.confidence_model = "calibrated";
    c.confidence_outcomes = rule;
    c.alpha = 0.0;
    c.budget = 10;
    c.horizon = 1;
    AagsPlanner planner(model, c);
    const Decision d = planner.plan(0);
    std::vector<std::uint64_t> counts;
    for (const auto& a : d.actions) counts.push_back(a.count);
    std::sort(counts.begin(), counts.end());
    return counts;
  };
  // observed: one action runs away with the budget; two: the counts stay balanced.
  const auto observed = root_counts("observed");
  const auto two = root_counts("two");
  EXPECT_GE(observed.back(), 6u) << observed[0] << "," << observed[1] << "," << observed[2];
  EXPECT_LE(two.back() - two.front(), 1u) << two[0] << "," << two[1] << "," << two[2];
}

TEST(MonotoneConfidence, CalibratedRobustPlanOnSailingWorksAndSplitsTheRootBudget) {
  // The issue's command. With the observed rule the root counts of this start state run away
  // (one action takes the trajectories after its 3rd sample); with the default they differ by
  // at most one, and the chosen action is the one with the greatest Q⁻ (α = 0).
  for (const char* rule : {"two", "observed"}) {
    const testing_cli::CliRun run = testing_cli::run_cli(
        std::string("plan --env sailing --planner aags --planner-config "
                    "'{\"profile\":\"paper\",\"confidence_model\":\"calibrated\",\"alpha\":0,\"confidence_outcomes\":\"") +
        rule + "\"}' --json");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json d = nlohmann::json::parse(run.out);
    std::vector<std::uint64_t> counts;
    std::size_t best = 0;
    for (std::size_t a = 0; a < d.at("actions").size(); ++a) {
      counts.push_back(d.at("actions")[a].at("count").get<std::uint64_t>());
      if (d.at("actions")[a].at("lower").get<double>() > d.at("actions")[best].at("lower").get<double>()) best = a;
    }
    const auto [low, high] = std::minmax_element(counts.begin(), counts.end());
    if (std::string(rule) == "two") {
      EXPECT_LE(*high - *low, 1u) << run.out;
      EXPECT_EQ(d.at("action").get<std::size_t>(), d.at("actions")[best].at("action").get<std::size_t>());
    } else {
      EXPECT_GE(*high - *low, 3u) << run.out;
    }
  }
}

}  // namespace
}  // namespace aags
