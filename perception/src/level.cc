// Automatic levelling: RANSAC for the floor plane with PCL's sample consensus.

#include "level.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "slipnav/perception/cloud.h"

namespace slipnav::perception::internal {

Eigen::Vector3d EstimateUp(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& guess,
                           double max_tilt_rad) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub(new pcl::PointCloud<pcl::PointXYZ>);
  const std::size_t step = std::max<std::size_t>(1, points.size() / 50000);
  for (std::size_t i = 0; i < points.size(); i += step)
    sub->push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // PCL seeds its generator with a constant: repeatable
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(guess.normalized().cast<float>());
  seg.setEpsAngle(max_tilt_rad);
  seg.setDistanceThreshold(0.03);
  seg.setMaxIterations(1000);
  seg.setInputCloud(sub);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeff;
  seg.segment(inliers, coeff);
  if (coeff.values.size() != 4 || inliers.indices.size() < 50)
    throw InputError("automatic levelling found no floor plane within the allowed tilt of the up guess");
  Eigen::Vector3d n(coeff.values[0], coeff.values[1], coeff.values[2]);
  n.normalize();
  if (n.dot(guess) < 0.0) n = -n;
  return n;
}

}  // namespace slipnav::perception::internal
