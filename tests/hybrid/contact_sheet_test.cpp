#include "engine/hybrid/contact_sheet.h"

#include <gtest/gtest.h>

#include "engine/pusher/pusher.h"

namespace pushtamp::hybrid {
namespace {

TEST(ContactSheet, HasAPanelPerPushAndTheFinalView) {
  const pusher::PusherGeometry g = pusher::PusherGeometry::Default();
  cv::Mat objects(100, 100, CV_8U, cv::Scalar(0));
  objects(cv::Rect(40, 40, 20, 14)).setTo(1);
  pusher::EpisodePush p;
  p.action = {2, 12, 9, 12};
  p.valid = true;
  p.objects_before = objects;
  p.objects_after = objects;
  const cv::Mat view(240, 320, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat one = ContactSheet(objects, {p}, g.object_grid, g.push_grid, view, "t", 4);
  const cv::Mat five = ContactSheet(objects, {p, p, p, p, p}, g.object_grid, g.push_grid, view, "t", 4);
  EXPECT_EQ(one.type(), CV_8UC3);
  // six panels need a second row
  EXPECT_GT(five.rows, one.rows);
  EXPECT_EQ(five.cols, one.cols);
  // the valid push is drawn green on the start panel
  cv::Mat green;
  cv::inRange(one, cv::Scalar(30, 170, 50), cv::Scalar(50, 190, 70), green);
  EXPECT_GT(cv::countNonZero(green), 10);
}

}  // namespace
}  // namespace pushtamp::hybrid
