// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * mcvolume's enum types. Their values are lib's (core/frame_set.h,
 * core/measure.h, core/sampler.h, core/tracker.h), value for value, so that a setting maps to lib by a
 * cast; the static_asserts hold them together.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvolumeprivate.h"
#include "gstmcvutil.h"

static_assert ((int) mcv::TriggerKind::kEverySet == GST_MCVOLUME_TRIGGER_EVERY_SET &&
    (int) mcv::TriggerKind::kPerObject == GST_MCVOLUME_TRIGGER_PER_OBJECT, "trigger");
static_assert ((int) mcv::SamplerKind::kRandom == GST_MCVOLUME_SAMPLER_RANDOM &&
    (int) mcv::SamplerKind::kSobol == GST_MCVOLUME_SAMPLER_SOBOL, "sampler");
static_assert ((int) mcv::BoundsKind::kPaper == GST_MCVOLUME_BOUNDS_PAPER &&
    (int) mcv::BoundsKind::kTight == GST_MCVOLUME_BOUNDS_TIGHT, "bounds");
static_assert ((int) mcv::MethodKind::kMonteCarlo == GST_MCVOLUME_METHOD_MONTE_CARLO &&
    (int) mcv::MethodKind::kCarving == GST_MCVOLUME_METHOD_CARVING &&
    (int) mcv::MethodKind::kStratified == GST_MCVOLUME_METHOD_STRATIFIED, "method");
static_assert ((int) mcv::CombineKind::kMedian == GST_MCVOLUME_COMBINE_MEDIAN &&
    (int) mcv::CombineKind::kMean == GST_MCVOLUME_COMBINE_MEAN &&
    (int) mcv::CombineKind::kPassage == GST_MCVOLUME_COMBINE_PASSAGE, "combine");

GType
gst_mcvolume_sampler_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_SAMPLER_RANDOM, "Uniform pseudo-random points (the paper's)", "random"},
    {GST_MCVOLUME_SAMPLER_SOBOL,
        "Randomized quasi-Monte Carlo: scrambled Sobol' points", "sobol"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeSampler", values);
}

GType
gst_mcvolume_bounds_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_BOUNDS_PAPER,
        "The paper's box: top rectangle on the belt, side top point on the nearest face",
        "paper"},
    {GST_MCVOLUME_BOUNDS_TIGHT,
        "Bounds of the intersection of the silhouette cones (never cuts the object)",
        "tight"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeBounds", values);
}

GType
gst_mcvolume_trigger_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_TRIGGER_EVERY_SET, "One record per frame set (per object when the top "
          "view shows several)", "every-set"},
    {GST_MCVOLUME_TRIGGER_PER_OBJECT, "One record per object, when it leaves the view: "
          "followed across sets on a moving belt, combined over the sets where it is "
          "fully inside every view", "per-object"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeTrigger", values);
}

GType
gst_mcvolume_combine_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_COMBINE_MEDIAN, "Median of the per-set volumes", "median"},
    {GST_MCVOLUME_COMBINE_MEAN, "Mean of the per-set volumes", "mean"},
    {GST_MCVOLUME_COMBINE_PASSAGE, "One measurement over every view of the object's "
          "passage, each set's cameras placed by the object's displacement (the sets' median "
          "when no rigid translation explains them)", "passage"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeCombine", values);
}

GType
gst_mcvolume_method_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_METHOD_MONTE_CARLO, "Monte Carlo points in the box (the paper's method)",
        "monte-carlo"},
    {GST_MCVOLUME_METHOD_CARVING, "Space carving: voxels of a regular grid in the box whose "
          "centres project inside every silhouette (the paper's comparison)", "carving"},
    {GST_MCVOLUME_METHOD_STRATIFIED, "Monte Carlo points only in the box's cells that the "
          "silhouettes do not decide: cells surely inside count whole, cells surely outside "
          "not at all ('cells' of them; volume is not box-volume x hits / points)",
        "stratified"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeMethod", values);
}
