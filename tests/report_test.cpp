// `aags report` and its statistics: means, percentile-bootstrap CIs and paired
// differences on hand-made data whose values are computed by hand below.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/report.hpp"
#include "aags/rng.hpp"

namespace fs = std::filesystem;
using aags::experiment::Interval;
using nlohmann::json;

namespace {

TEST(Quantile, Type7InterpolatesBetweenOrderStatistics) {
  const std::vector<double> x = {1, 2, 4, 8};
  EXPECT_DOUBLE_EQ(aags::experiment::quantile_sorted(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(aags::experiment::quantile_sorted(x, 1.0), 8.0);
  EXPECT_DOUBLE_EQ(aags::experiment::quantile_sorted(x, 0.5), 3.0);   // h = 1.5
  EXPECT_DOUBLE_EQ(aags::experiment::quantile_sorted(x, 0.25), 1.75); // h = 0.75
}

TEST(Bootstrap, ConstantDataGiveADegenerateInterval) {
  const std::vector<double> x(7, 3.5);
  const Interval i = aags::experiment::bootstrap_mean(x, 1);
  EXPECT_DOUBLE_EQ(i.mean, 3.5);
  EXPECT_DOUBLE_EQ(i.low, 3.5);
  EXPECT_DOUBLE_EQ(i.high, 3.5);
}

TEST(Bootstrap, TwoValuesGiveTheExtremesOfTheResampledMeans) {
  // Resampled means of {0, 1}: 0 w.p. 1/4, 1/2 w.p. 1/2, 1 w.p. 1/4, so with 10000
  // resamples the 2.5% and 97.5% quantiles are 0 and 1 (the chance that fewer than 250
  // resamples are 0 is below 1e-30).
  const std::vector<double> x = {0.0, 1.0};
  const Interval i = aags::experiment::bootstrap_mean(x, 42);
  EXPECT_DOUBLE_EQ(i.mean, 0.5);
  EXPECT_DOUBLE_EQ(i.low, 0.0);
  EXPECT_DOUBLE_EQ(i.high, 1.0);
}

TEST(Bootstrap, IntervalMatchesTheNormalApproximationForALargeSample) {
  // 400 uniform(0, 1) values: the CI of the mean is about mean ± 1.96·s/√n. With 10000
  // resamples the percentile endpoints have Monte-Carlo error ~1% of the half-width, and
  // the bootstrap's own n/(n-1) bias is 0.1%: 5% tolerance is ample and still catches a
  // wrong level (a 90% interval is 16% narrower) or a wrong scale.
  aags::Rng rng(3);
  std::vector<double> x(400);
  for (double& v : x) v = rng.uniform();
  double mean = 0.0, var = 0.0;
  for (double v : x) mean += v / 400.0;
  for (double v : x) var += (v - mean) * (v - mean) / 399.0;
  const double half = 1.959964 * std::sqrt(var / 400.0);
  const Interval i = aags::experiment::bootstrap_mean(x, 9);
  EXPECT_NEAR(i.mean, mean, 1e-12);
  EXPECT_NEAR(i.high - i.low, 2 * half, 0.05 * 2 * half);
  EXPECT_NEAR(0.5 * (i.high + i.low), mean, 0.05 * half);
  // Same seed, same interval; the interval contains the mean.
  const Interval again = aags::experiment::bootstrap_mean(x, 9);
  EXPECT_EQ(again.low, i.low);
  EXPECT_EQ(again.high, i.high);
  EXPECT_LT(i.low, mean);
  EXPECT_GT(i.high, mean);
}

json record(const std::string& label, int trial, double reward, int reef) {
  return {{"label", label},
          {"planner", label == "UCT" ? "uct" : "aags"},
          {"trial", trial},
          {"total_reward", reward},
          {"reef_steps", reef},
          {"decision_seconds", {{"median", 0.001 * (trial + 1)}, {"mean", 0.0}, {"max", 0.0}}},
          {"samples", {{"per_decision_mean", 100.0 + trial}, {"total", 0}, {"per_decision_max", 0}}}};
}

json hand_config() {
  return {{"env", "sailing"},
          {"trials", 4},
          {"planners", {{{"label", "UCT"}, {"planner", "uct"}}, {{"label", "AAGS"}, {"planner", "aags"}}, {{"label", "none"}, {"planner", "aags"}}}}};
}

// UCT rewards 10, 20, 30, 40 (reef 0, 2, 4, 6); AAGS rewards 15, 21, 38 on trials 0..2
// (reef 1, 1, 1). Hand computation: UCT mean reward 25, mean reef 3; AAGS mean reward
// 74/3, reef 1; paired (trials 0..2) reward differences 5, 1, 8 -> mean 14/3; reef
// differences 1, -1, -3 -> mean -1.
std::vector<json> hand_records() {
  return {record("UCT", 0, 10, 0), record("UCT", 1, 20, 2), record("UCT", 2, 30, 4), record("UCT", 3, 40, 6),
          record("AAGS", 0, 15, 1), record("AAGS", 1, 21, 1), record("AAGS", 2, 38, 1)};
}

TEST(Summarize, MeansAndPairedDifferencesEqualTheHandComputation) {
  const auto report = aags::experiment::summarize(hand_config(), hand_records(), std::nullopt);
  ASSERT_TRUE(report.baseline);
  EXPECT_EQ(*report.baseline, "UCT");  // the first UCT entry by default
  ASSERT_EQ(report.entries.size(), 3u);
  const auto& uct = report.entries[0];
  const auto& aags_entry = report.entries[1];
  EXPECT_EQ(uct.trials, 4u);
  EXPECT_DOUBLE_EQ(uct.reward.mean, 25.0);
  EXPECT_DOUBLE_EQ(uct.metrics.at(0).value->mean, 3.0);
  EXPECT_DOUBLE_EQ(uct.median_decision_seconds, 0.0025);  // median of 1, 2, 3, 4 ms
  EXPECT_DOUBLE_EQ(uct.samples_per_decision, 101.5);
  EXPECT_DOUBLE_EQ(uct.reward_difference->mean, 0.0);
  EXPECT_DOUBLE_EQ(uct.reward_difference->low, 0.0);  // the baseline against itself
  EXPECT_EQ(aags_entry.trials, 3u);
  EXPECT_EQ(aags_entry.paired, 3u);
  EXPECT_DOUBLE_EQ(aags_entry.reward.mean, 74.0 / 3.0);
  EXPECT_DOUBLE_EQ(aags_entry.metrics.at(0).value->mean, 1.0);
  EXPECT_DOUBLE_EQ(aags_entry.metrics.at(0).value->low, 1.0);
  EXPECT_DOUBLE_EQ(aags_entry.reward_difference->mean, 14.0 / 3.0);
  EXPECT_DOUBLE_EQ(aags_entry.metrics.at(0).difference->mean, -1.0);
  // Bootstrap means of n values lie between the smallest and largest value: the paired
  // reward interval is within [1, 8] and contains the mean.
  EXPECT_GE(aags_entry.reward_difference->low, 1.0);
  EXPECT_LE(aags_entry.reward_difference->high, 8.0);
  EXPECT_LT(aags_entry.reward_difference->low, 14.0 / 3.0);
  EXPECT_GT(aags_entry.reward_difference->high, 14.0 / 3.0);
  EXPECT_EQ(report.entries[2].trials, 0u);

  // Another baseline; an unknown one is a user error.
  const auto other = aags::experiment::summarize(hand_config(), hand_records(), std::string("AAGS"));
  EXPECT_DOUBLE_EQ(other.entries[0].reward_difference->mean, -14.0 / 3.0);
  EXPECT_THROW(aags::experiment::summarize(hand_config(), hand_records(), std::string("GBOP")), aags::InvalidArgument);
}

// AAGS records with diagnostics: h_margin 0.1, 0.2 and (trial 2) null, vacuous 0.5, 1.0,
// 0.75; UCT records (of hand_records) written before the diagnostics existed, except trial
// 0, which has h_margin 0.4 and vacuous_fraction null (UCT has no bounds).
std::vector<json> records_with_diagnostics() {
  std::vector<json> records = hand_records();
  const double margins[3] = {0.1, 0.2, 0.0};
  const double vacuous[3] = {0.5, 1.0, 0.75};
  const double widths[3] = {0.5, 1.0, 0.0};
  for (json& r : records) {
    const int trial = r.at("trial").get<int>();
    if (r.at("label") == "AAGS") {
      r["diagnostics"] = {{"h_margin", trial == 2 ? json() : json(margins[trial])},
                          {"vacuous_fraction", vacuous[trial]},
                          {"interval_width", widths[trial]}};
    } else if (trial == 0) {
      r["diagnostics"] = {{"h_margin", 0.4}, {"vacuous_fraction", nullptr}, {"interval_width", nullptr}};
    }
  }
  return records;
}

TEST(Summarize, DiagnosticsMeansOverTheRecordsThatHaveThem) {
  const auto report = aags::experiment::summarize(hand_config(), records_with_diagnostics(), std::nullopt);
  const auto& uct = report.entries[0];
  const auto& aags_entry = report.entries[1];
  ASSERT_TRUE(aags_entry.h_margin && aags_entry.vacuous_fraction);
  EXPECT_NEAR(*aags_entry.h_margin, 0.15, 1e-15);  // (0.1 + 0.2)/2: trial 2's null is left out
  EXPECT_DOUBLE_EQ(*aags_entry.vacuous_fraction, 0.75);  // (0.5 + 1 + 0.75)/3
  ASSERT_TRUE(aags_entry.interval_width);
  EXPECT_DOUBLE_EQ(*aags_entry.interval_width, 0.5);  // (0.5 + 1 + 0)/3
  EXPECT_FALSE(uct.interval_width);
  ASSERT_TRUE(uct.h_margin);
  EXPECT_DOUBLE_EQ(*uct.h_margin, 0.4);  // trial 0 only: the others are old records
  EXPECT_FALSE(uct.vacuous_fraction);
  EXPECT_FALSE(report.entries[2].h_margin);  // no records at all
  // Old records only: the rest of the report is as before, the diagnostics absent.
  const auto old = aags::experiment::summarize(hand_config(), hand_records(), std::nullopt);
  EXPECT_FALSE(old.entries[1].h_margin);
  EXPECT_DOUBLE_EQ(old.entries[1].reward.mean, aags_entry.reward.mean);
}

std::string read_file(const fs::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(ReportCommand, TableAndCsvFromAHandMadeStudyDirectory) {
  const fs::path dir = fs::temp_directory_path() / ("aags_report_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << hand_config().dump(2);
  {
    std::ofstream lines(dir / "trials.jsonl");
    for (const json& r : hand_records()) lines << r.dump() << '\n';
  }
  const std::string command = std::string(AAGS_CLI_PATH) + " report " + dir.string() + " --csv > " +
                              (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir / "err.txt");
  const std::string table = read_file(dir / "out.txt");
  EXPECT_THAT(table, testing::HasSubstr("25.0 ["));   // UCT mean reward
  EXPECT_THAT(table, testing::HasSubstr("24.7 ["));   // AAGS 74/3
  EXPECT_THAT(table, testing::HasSubstr("(no records)"));
  const std::string csv = read_file(dir / "summary.csv");
  std::istringstream rows(csv);
  std::string header, uct, aags_row;
  std::getline(rows, header);
  std::getline(rows, uct);
  std::getline(rows, aags_row);
  EXPECT_THAT(header, testing::StartsWith("label,planner,trials,reward_mean"));
  EXPECT_THAT(uct, testing::StartsWith("\"UCT\",uct,4,25,"));
  EXPECT_THAT(aags_row, testing::StartsWith("\"AAGS\",aags,3,24.66666666666666"));
  EXPECT_THAT(aags_row, testing::HasSubstr(",\"UCT\",3,4.666666666666667"));
  // Records without diagnostics: the last three columns are empty, the table shows "-".
  EXPECT_THAT(header, testing::EndsWith(",samples_per_decision,h_margin,vacuous_fraction,interval_width"));
  EXPECT_THAT(aags_row, testing::EndsWith(",,,"));
  EXPECT_THAT(table, testing::HasSubstr("h_margin"));

  // An unknown baseline: exit 2, nothing on stdout.
  const std::string bad = std::string(AAGS_CLI_PATH) + " report " + dir.string() + " --baseline GBOP > " +
                          (dir / "out2.txt").string() + " 2> " + (dir / "err2.txt").string();
  const int status = std::system(bad.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_TRUE(read_file(dir / "out2.txt").empty());
  EXPECT_THAT(read_file(dir / "err2.txt"), testing::HasSubstr("--baseline"));
  fs::remove_all(dir);
}

TEST(ReportCommand, ShowsTheDiagnosticsMeans) {
  const fs::path dir = fs::temp_directory_path() / ("aags_report_diag_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << hand_config().dump(2);
  {
    std::ofstream lines(dir / "trials.jsonl");
    for (const json& r : records_with_diagnostics()) lines << r.dump() << '\n';
  }
  const std::string base = std::string(AAGS_CLI_PATH) + " report " + dir.string();
  ASSERT_EQ(std::system((base + " --csv > " + (dir / "out.txt").string()).c_str()), 0);
  const std::string table = read_file(dir / "out.txt");
  std::istringstream table_rows(table);
  std::string table_header, table_uct, table_aags;
  std::getline(table_rows, table_header);
  std::getline(table_rows, table_uct);
  std::getline(table_rows, table_aags);
  EXPECT_THAT(table_header, testing::EndsWith("h_margin  vacuous    width"));
  EXPECT_THAT(table_aags, testing::EndsWith(" 0.15     0.75      0.5"));
  EXPECT_THAT(table_uct, testing::EndsWith(" 0.4        -        -"));
  std::istringstream csv(read_file(dir / "summary.csv"));
  std::string header, uct, aags_row;
  std::getline(csv, header);
  std::getline(csv, uct);
  std::getline(csv, aags_row);
  // The last three fields: h_margin, vacuous_fraction, interval_width (empty when absent).
  const auto from_end = [](const std::string& row, std::size_t k) {  // k = 1: the last field
    std::size_t end = row.size();
    for (std::size_t i = 1; i < k; ++i) end = row.rfind(',', end - 1);
    const std::size_t begin = row.rfind(',', end - 1) + 1;
    return row.substr(begin, end - begin);
  };
  EXPECT_NEAR(std::stod(from_end(aags_row, 3)), 0.15, 1e-15);
  EXPECT_EQ(std::stod(from_end(aags_row, 2)), 0.75);
  EXPECT_EQ(std::stod(from_end(aags_row, 1)), 0.5);
  EXPECT_EQ(std::stod(from_end(uct, 3)), 0.4);
  EXPECT_EQ(from_end(uct, 2), "");
  EXPECT_EQ(from_end(uct, 1), "");
  ASSERT_EQ(std::system((base + " --json > " + (dir / "out.json").string()).c_str()), 0);
  const json summary = json::parse(read_file(dir / "out.json"));
  EXPECT_NEAR(summary.at("entries")[1].at("h_margin").get<double>(), 0.15, 1e-15);
  EXPECT_DOUBLE_EQ(summary.at("entries")[1].at("vacuous_fraction").get<double>(), 0.75);
  EXPECT_TRUE(summary.at("entries")[0].at("vacuous_fraction").is_null());
  EXPECT_DOUBLE_EQ(summary.at("entries")[1].at("interval_width").get<double>(), 0.5);
  EXPECT_TRUE(summary.at("entries")[0].at("interval_width").is_null());
  fs::remove_all(dir);
}

}  // namespace
