/*
 * makeSinglePartModel (): a one-part object model from a fitted superquadric.
 */
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/object_model_from_fit.h>
#include <pcl/superquadric/recognition/part_match_constraints.h>

#include <gtest/gtest.h>

namespace sq = pcl::superquadric;

namespace
{
sq::Superquadric
carton ()
{
  // Elongated along local y (not z): the constraints must follow the minimal-inertia ordering, not the axes.
  return sq::Superquadric (Eigen::Vector3d (0.05, 0.12, 0.04), 0.3, 0.2, Eigen::Vector3d (0.1, -0.2, 0.8),
                           sq::rotationFromEulerZYZ (0.4, 1.1, -0.3));
}

sq::ObjectModel
make (const sq::Superquadric &fit, double rms, const sq::SinglePartModelOptions &options = {})
{
  sq::ObjectModel model;
  std::string error;
  EXPECT_TRUE (sq::makeSinglePartModel (fit, rms, options, model, error)) << error;
  return model;
}
} // namespace

TEST (SinglePartModel, PartIsTheFitAndConstraintsBracketItsOrderedDescriptor)
{
  sq::SinglePartModelOptions options;
  options.size_margin = 0.25;
  options.shape_margin = 0.3;
  const sq::ObjectModel model = make (carton (), 0.002, options);
  ASSERT_EQ (model.parts.size (), 1u);
  EXPECT_TRUE (model.parts[0].size.isApprox (carton ().getSize ()));
  EXPECT_DOUBLE_EQ (model.parts[0].e1, 0.3);
  EXPECT_DOUBLE_EQ (model.parts[0].e2, 0.2);
  EXPECT_EQ (model.central_part, model.parts[0].name);
  EXPECT_TRUE (model.joints.empty ());
  EXPECT_EQ (model.verification.min_real_matches, 1);
  EXPECT_NEAR (model.verification.max_fit_error, 0.006, 1e-12); // 3 x RMS (above 5% of 0.04)

  const sq::PartConstraints &c = model.constraints.at (model.parts[0].name);
  ASSERT_TRUE (c.size[0] && c.size[1] && c.size[2] && c.shape[0] && c.shape[1] && c.volume && c.extended_volume);
  // Main (minimal-inertia) axis: local y, a'_1 = 0.12.
  EXPECT_NEAR (c.size[0]->min, 0.12 / 1.25, 1e-12);
  EXPECT_NEAR (c.size[0]->max, 0.12 * 1.25, 1e-12);
  EXPECT_NEAR (c.size[2]->max, 0.04 * 1.25, 1e-12);
  const double v = carton ().volume ();
  EXPECT_NEAR (c.volume->min, v / (1.25 * 1.25 * 1.25), 1e-12);
  EXPECT_NEAR (c.volume->max, v * 1.25 * 1.25 * 1.25, 1e-12);
  EXPECT_NEAR (c.extended_distance, 0.12, 1e-12);
  EXPECT_GE (c.shape[0]->min, 0.0);

  // The fit itself passes every unary constraint; a part 1.5 times longer fails the size constraint.
  sq::ScenePartFeatures f;
  f.descriptor = sq::inertiaOrderedDescriptor (carton ());
  f.volume = v;
  EXPECT_TRUE (sq::checkUnaryConstraints (c, f, v, 0, false).ok ());
  sq::Superquadric longer = carton ();
  longer.setSize (Eigen::Vector3d (0.05, 0.18, 0.04));
  f.descriptor = sq::inertiaOrderedDescriptor (longer);
  f.volume = longer.volume ();
  EXPECT_FALSE (sq::checkUnaryConstraints (c, f, f.volume, 0, false).ok ());
}

TEST (SinglePartModel, JsonRoundTrip)
{
  const sq::ObjectModel model = make (carton (), 0.001);
  sq::ObjectModel back;
  std::string error;
  ASSERT_TRUE (sq::parseObjectModel (sq::toJson (model), back, error)) << error;
  EXPECT_EQ (sq::toJson (back), sq::toJson (model));
}

TEST (SinglePartModel, RecognisedAtAnotherPoseAndNotWhenTooSmall)
{
  const sq::ObjectModel model = make (carton (), 0.001);
  sq::SuperquadricPart part;
  part.label = 7;
  part.model = carton ();
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity ();
  moved.rotate (Eigen::AngleAxisd (2.0, Eigen::Vector3d (0.3, -1.0, 0.2).normalized ()));
  moved.translation () = Eigen::Vector3d (-0.4, 0.1, 1.5);
  part.model.setPose (moved * carton ().getPose ());
  sq::SuperquadricPart small = part;
  small.label = 8;
  small.model.setSize (carton ().getSize () * 0.4);
  small.model.setTranslation (Eigen::Vector3d (0.5, 0.5, 1.5));
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({model});
  recognition.setSceneParts ({small, part});
  std::vector<sq::RecognitionHypothesis> detections;
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_EQ (detections.size (), 1u);
  ASSERT_TRUE (detections[0].matches[0].scene_label);
  EXPECT_EQ (*detections[0].matches[0].scene_label, 7u);
  EXPECT_LT ((detections[0].parts[0].getTranslation () - part.model.getTranslation ()).norm (), 1e-3);
}

TEST (SinglePartModel, RejectsBadInput)
{
  sq::ObjectModel model;
  model.name = "unchanged";
  std::string error;
  sq::SinglePartModelOptions options;
  EXPECT_FALSE (sq::makeSinglePartModel (carton (), -1.0, options, model, error));
  EXPECT_FALSE (sq::makeSinglePartModel (carton (), std::nan (""), options, model, error));
  sq::Superquadric bad = carton ();
  bad.setShape (2.5, 0.5);
  EXPECT_FALSE (sq::makeSinglePartModel (bad, 0.001, options, model, error));
  bad.setShape (0.5, 0.5);
  bad.setSize (Eigen::Vector3d (0.1, 0.0, 0.1));
  EXPECT_FALSE (sq::makeSinglePartModel (bad, 0.001, options, model, error));
  for (auto change : std::vector<void (*) (sq::SinglePartModelOptions &)> {
           [] (sq::SinglePartModelOptions &o) { o.size_margin = 0.0; },
           [] (sq::SinglePartModelOptions &o) { o.shape_margin = -1.0; },
           [] (sq::SinglePartModelOptions &o) { o.fit_error_factor = std::nan (""); },
           [] (sq::SinglePartModelOptions &o) { o.extended_distance_factor = -0.5; },
           [] (sq::SinglePartModelOptions &o) { o.units = "inch"; },
           [] (sq::SinglePartModelOptions &o) { o.name.clear (); }})
  {
    sq::SinglePartModelOptions o;
    change (o);
    error.clear ();
    EXPECT_FALSE (sq::makeSinglePartModel (carton (), 0.001, o, model, error));
    EXPECT_FALSE (error.empty ());
  }
  // A perfect fit with no floor on E would give E = 0.
  options.min_fit_error_fraction = 0.0;
  EXPECT_FALSE (sq::makeSinglePartModel (carton (), 0.0, options, model, error));
  EXPECT_EQ (model.name, "unchanged");
}
