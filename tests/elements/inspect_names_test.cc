// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// What gst-inspect shows of the plugin's three elements: one Author for all,
// every type the plugin registers named GstMcVolume..., and one meaning for
// `blur` (silhouettesegment's kernel size; mcvscenesrc's sigma is
// `blur-sigma`, its old name `blur` a deprecated alias that sets it).
#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include "gst_environment.h"

#include <cstring>
#include <set>
#include <string>
#include <vector>

namespace {

const char* const kElements[] = {"mcvolume", "silhouettesegment", "mcvscenesrc"};

bool HasPrefix(const char* s, const char* prefix) {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

// The element's own properties (not its base classes').
std::vector<GParamSpec*> OwnProperties(GType type) {
  guint n = 0;
  GParamSpec** specs = g_object_class_list_properties(
      static_cast<GObjectClass*>(g_type_class_peek(type)), &n);
  std::vector<GParamSpec*> own;
  for (guint i = 0; i < n; ++i)
    if (specs[i]->owner_type == type) own.push_back(specs[i]);
  g_free(specs);
  return own;
}

TEST(InspectNames, EveryElementHasTheSameAuthor) {
  for (const char* name : kElements) {
    GstElementFactory* f = gst_element_factory_find(name);
    ASSERT_NE(f, nullptr) << name;
    EXPECT_STREQ(gst_element_factory_get_metadata(f, GST_ELEMENT_METADATA_AUTHOR),
                 "gst-mcvolume developers")
        << name;
    gst_object_unref(f);
  }
}

// The scheme of docs/PIPELINES.md and docs/DEVELOPING.md: the elements, mcvolume's pad, and every
// enum an element's own property takes are GstMcVolume...
TEST(InspectNames, EveryTypeThePluginRegistersIsGstMcVolume) {
  std::set<std::string> seen;
  for (const char* name : kElements) {
    GstElementFactory* f = gst_element_factory_find(name);
    ASSERT_NE(f, nullptr) << name;
    GstPluginFeature* loaded = gst_plugin_feature_load(GST_PLUGIN_FEATURE(f));
    ASSERT_NE(loaded, nullptr) << name;
    const GType type = gst_element_factory_get_element_type(GST_ELEMENT_FACTORY(loaded));
    ASSERT_NE(type, G_TYPE_INVALID) << name;
    g_type_class_ref(type);
    seen.insert(g_type_name(type));
    for (GParamSpec* spec : OwnProperties(type)) {
      const GType vt = spec->value_type;
      if (G_TYPE_IS_ENUM(vt) || G_TYPE_IS_FLAGS(vt)) seen.insert(g_type_name(vt));
    }
    GstElementClass* klass = static_cast<GstElementClass*>(g_type_class_peek(type));
    for (const GList* l = gst_element_class_get_pad_template_list(klass); l; l = l->next) {
      const GType pad_type = GST_PAD_TEMPLATE_GTYPE(GST_PAD_TEMPLATE(l->data));
      // GStreamer's own pad classes (mcvolume's src pad is an
      // aggregator's) are not the plugin's.
      const char* pad_name = g_type_name(pad_type);
      if (pad_type != G_TYPE_NONE && !HasPrefix(pad_name, "GstPad") &&
          std::strcmp(pad_name, "GstAggregatorPad") != 0)
        seen.insert(pad_name);
    }
    gst_object_unref(loaded);
    gst_object_unref(f);
  }
  for (const char* expected :
       {"GstMcVolume", "GstMcVolumePad", "GstMcVolumeSceneSrc", "GstMcVolumeSilhouetteSegment",
        "GstMcVolumeSceneSrcShape", "GstMcVolumeSilhouetteSegmentMethod", "GstMcVolumeSampler"})
    EXPECT_EQ(seen.count(expected), 1u) << expected << " not registered";
  for (const std::string& t : seen)
    EXPECT_TRUE(HasPrefix(t.c_str(), "GstMcVolume")) << t << " does not follow GstMcVolume...";
}

TEST(InspectNames, SegmentBlurIsAKernelSizeAndNotDeprecated) {
  GstElement* seg = gst_element_factory_make("silhouettesegment", nullptr);
  ASSERT_NE(seg, nullptr);
  GParamSpec* blur = g_object_class_find_property(G_OBJECT_GET_CLASS(seg), "blur");
  ASSERT_NE(blur, nullptr);
  EXPECT_EQ(blur->value_type, G_TYPE_INT);
  EXPECT_EQ(blur->flags & G_PARAM_DEPRECATED, 0) << "silhouettesegment's blur is the current name";
  EXPECT_NE(std::strstr(g_param_spec_get_blurb(blur), "kernel size"), nullptr);
  gst_object_unref(seg);
}

TEST(InspectNames, SceneSrcBlurIsADeprecatedAliasOfBlurSigma) {
  GstElement* src = gst_element_factory_make("mcvscenesrc", nullptr);
  ASSERT_NE(src, nullptr);
  GObjectClass* klass = G_OBJECT_GET_CLASS(src);
  GParamSpec* sigma = g_object_class_find_property(klass, "blur-sigma");
  GParamSpec* old = g_object_class_find_property(klass, "blur");
  ASSERT_NE(sigma, nullptr);
  ASSERT_NE(old, nullptr);
  EXPECT_EQ(sigma->flags & G_PARAM_DEPRECATED, 0);
  EXPECT_NE(old->flags & G_PARAM_DEPRECATED, 0) << "gst-inspect must flag blur deprecated";
  EXPECT_TRUE(HasPrefix(g_param_spec_get_blurb(old), "Deprecated: use blur-sigma"))
      << g_param_spec_get_blurb(old);
  EXPECT_NE(std::strstr(g_param_spec_get_blurb(sigma), "sigma"), nullptr);

  gdouble s = -1, b = -1;
  g_object_set(src, "blur", 1.75, nullptr);
  g_object_get(src, "blur-sigma", &s, "blur", &b, nullptr);
  EXPECT_DOUBLE_EQ(s, 1.75) << "setting blur sets blur-sigma";
  EXPECT_DOUBLE_EQ(b, 1.75);
  g_object_set(src, "blur-sigma", 0.5, nullptr);
  g_object_get(src, "blur-sigma", &s, "blur", &b, nullptr);
  EXPECT_DOUBLE_EQ(s, 0.5);
  EXPECT_DOUBLE_EQ(b, 0.5) << "blur reads blur-sigma";
  gst_object_unref(src);
}

// One frame of the top camera's view (GRAY8) from a launch fragment.
std::vector<guint8> Render(const std::string& src_props) {
  const std::string launch = "mcvscenesrc camera=0 num-buffers=1 " + src_props +
                             " ! video/x-raw,format=GRAY8 ! appsink name=out sync=false";
  GError* err = nullptr;
  GstElement* pipeline = gst_parse_launch(launch.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "");
  if (!pipeline) return {};
  GstElement* sink = gst_bin_get_by_name(GST_BIN(pipeline), "out");
  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 60 * GST_SECOND);
  std::vector<guint8> bytes;
  EXPECT_NE(sample, nullptr) << launch;
  if (sample) {
    GstMapInfo map;
    GstBuffer* buf = gst_sample_get_buffer(sample);
    EXPECT_TRUE(gst_buffer_map(buf, &map, GST_MAP_READ));
    bytes.assign(map.data, map.data + map.size);
    gst_buffer_unmap(buf, &map);
    gst_sample_unref(sample);
  }
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(sink);
  gst_object_unref(pipeline);
  return bytes;
}

// In a gst-launch line the old name still renders what the new one does.
TEST(InspectNames, SceneSrcBlurInALaunchLineRendersAsBlurSigma) {
  const std::vector<guint8> sharp = Render("");
  const std::vector<guint8> by_sigma = Render("blur-sigma=2.0");
  const std::vector<guint8> by_alias = Render("blur=2.0");
  ASSERT_FALSE(sharp.empty());
  ASSERT_EQ(by_sigma.size(), sharp.size());
  EXPECT_NE(by_sigma, sharp) << "blur-sigma=2.0 must soften the image";
  EXPECT_EQ(by_alias, by_sigma) << "blur=2.0 must render exactly as blur-sigma=2.0";
}

}  // namespace
