// The thesis application's predictors as types (apps/thesis/predictors.hpp): a list is
// looked up by name, refuses a name it does not hold by naming the ones it does, and a
// predictor written here, outside apps/thesis, runs through the same lists as the built-in
// ones with no edit to them.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "thesis/experiments_impl.hpp"
#include "thesis/prediction_experiment.hpp"

namespace {

using namespace parallax;
using namespace parallax::thesis;

// A predictor of the test's own: no prediction, as `Raw`, under another name.
struct Echo {
  static constexpr Predictor id{"echo"};
  static ThesisRun moving(const thesis::detail::MovingArgs& a) {
    return thesis::detail::moving_with(a, predict::None{});
  }
  static std::vector<Vec2<double>> forecasts(const ForecastInput& in, const PredictionSetup&) {
    return in.measurements;
  }
};

TEST(ThesisPredictors, TheListHoldsEveryPredictorInTheOrderOfTheTables) {
  std::string names;
  for (Predictor p : ThesisPredictors::ids()) names += std::string(to_string(p)) + " ";
  EXPECT_EQ(names, "raw kf rls ekf ukf ");
  ASSERT_TRUE(ThesisPredictors::find("ekf"));
  EXPECT_EQ(*ThesisPredictors::find("ekf"), Ekf::id);
  EXPECT_FALSE(ThesisPredictors::find("echo"));
  EXPECT_FALSE(ThesisPredictors::find(""));
  EXPECT_EQ(Predictor(), Raw::id);  // default: no predictor
}

TEST(ThesisPredictors, ARunByAnUnlistedNameIsRefusedNamingTheList) {
  const ThesisSetup setup = setup_for(Setting::parallax);
  try {
    (void)run_thesis_moving(Camera::verged, Echo::id, MovingLaw::integral, setup);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown predictor 'echo'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("raw, kf, rls, ekf, ukf"), std::string::npos) << e.what();
  }
}

TEST(ThesisPredictors, APredictorOfOneNewTypeRunsThroughTheListsLikeABuiltInOne) {
  ThesisSetup setup = setup_for(Setting::parallax);
  setup.moving_duration = 1.5;
  const PredictorTuning tuning = tuning_for(Setting::parallax);
  const CameraModel cam;
  const ArmModel arm;
  const Scenario sc = thesis_moving_scenario(Camera::verged, setup, cam, arm);
  const thesis::detail::MovingArgs args{
      Camera::verged, MovingLaw::integral, sc, setup, tuning, cam, arm, false, 20};
  using Mine = PredictorList<Kf, Echo>;
  const ThesisRun echo = run_listed<Mine>(Echo::id, args);
  const ThesisRun raw = run_listed(Raw::id, args);
  EXPECT_EQ(echo.predictor, Echo::id);
  EXPECT_EQ(echo.law, "pi");
  EXPECT_GT(echo.metrics.max_tracking_error_px, 0.0);
  // The same servo with no predictor: the same run to the bit.
  EXPECT_EQ(echo.metrics.max_tracking_error_px, raw.metrics.max_tracking_error_px);
  EXPECT_EQ(echo.metrics.convergence_time_s, raw.metrics.convergence_time_s);
  EXPECT_THROW((void)run_listed<Mine>(Rls::id, args), std::invalid_argument);

  // The prediction experiment over the same list: its scores follow the list's order and
  // the new one scores as the raw measurement does.
  PredictionSetup ps;
  const ImagePath path = circle_path(5);
  const PredictionRun mine = run_prediction<Mine>(path, ps);
  const PredictionRun all = run_prediction(path, ps);
  ASSERT_EQ(mine.predictors.size(), 2u);
  EXPECT_EQ(mine.predictors[1], Echo::id);
  EXPECT_EQ(mine.score_of(Echo::id).rms, all.score_of(Raw::id).rms);
  EXPECT_EQ(mine.score_of(Kf::id).rms, all.score_of(Kf::id).rms);
  EXPECT_LT(mine.score_of(Kf::id).rms, mine.score_of(Echo::id).rms);
  EXPECT_THROW((void)mine.score_of(Ukf::id), std::invalid_argument);
}

}  // namespace
