// taskrec-pcl-reference FILE.pcd [--repeat R] [--voxel M] [--plane-dist M] [--tolerance M] [--min-points N]
// PCL's own pipeline for the comparison in docs/objects.md: VoxelGrid, SACSegmentation (RANSAC plane),
// ExtractIndices (the points off the plane), EuclideanClusterExtraction. Built only when PCL is found; it
// prints the same JSON fields as taskrec-perceive, with medians over R repeats.
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: taskrec-pcl-reference FILE.pcd [--repeat R] [--voxel M] [--plane-dist M] "
                         "[--tolerance M] [--min-points N]\n");
    return 2;
  }
  int repeat = 1, min_points = 300;
  float voxel = 0.01f, plane_dist = 0.01f, tolerance = 0.02f;
  for (int k = 2; k + 1 < argc; k += 2) {
    const std::string a = argv[k];
    if (a == "--repeat") repeat = std::atoi(argv[k + 1]);
    else if (a == "--voxel") voxel = std::strtof(argv[k + 1], nullptr);
    else if (a == "--plane-dist") plane_dist = std::strtof(argv[k + 1], nullptr);
    else if (a == "--tolerance") tolerance = std::strtof(argv[k + 1], nullptr);
    else if (a == "--min-points") min_points = std::atoi(argv[k + 1]);
    else {
      std::fprintf(stderr, "taskrec-pcl-reference: unknown option `%s`\n", a.c_str());
      return 2;
    }
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (pcl::io::loadPCDFile(argv[1], *cloud) != 0) {
    std::fprintf(stderr, "taskrec-pcl-reference: %s: cannot be read\n", argv[1]);
    return 2;
  }
  using clock = std::chrono::steady_clock;
  const auto us = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  };
  std::vector<double> tv, tp, tc, tt;
  pcl::PointCloud<pcl::PointXYZ>::Ptr down(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::PointXYZ>::Ptr rest(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::ModelCoefficients coefficients;
  std::vector<pcl::PointIndices> clusters;
  for (int r = 0; r < std::max(repeat, 1); ++r) {
    const auto t0 = clock::now();
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    grid.setLeafSize(voxel, voxel, voxel);
    grid.filter(*down);
    const auto t1 = clock::now();
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setMaxIterations(1000);
    seg.setDistanceThreshold(plane_dist);
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    seg.setInputCloud(down);
    seg.segment(*inliers, coefficients);
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    extract.setInputCloud(down);
    extract.setIndices(inliers);
    extract.setNegative(true);
    extract.filter(*rest);
    const auto t2 = clock::now();
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(rest);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(tolerance);
    ec.setMinClusterSize(min_points);
    ec.setMaxClusterSize(100000000);
    ec.setSearchMethod(tree);
    ec.setInputCloud(rest);
    clusters.clear();
    ec.extract(clusters);
    const auto t3 = clock::now();
    tv.push_back(us(t0, t1));
    tp.push_back(us(t1, t2));
    tc.push_back(us(t2, t3));
    tt.push_back(us(t0, t3));
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::size_t input = 0;
  for (const auto& p : cloud->points) input += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  std::printf("{\"input_points\":%zu,\"downsampled_points\":%zu,\"plane\":[", input, down->size());
  for (std::size_t k = 0; k < coefficients.values.size(); ++k)
    std::printf("%s%.9g", k ? "," : "", coefficients.values[k]);
  std::printf("],\"clusters\":[");
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    double c[3] = {0, 0, 0};
    for (int i : clusters[k].indices) {
      c[0] += (*rest)[static_cast<std::size_t>(i)].x;
      c[1] += (*rest)[static_cast<std::size_t>(i)].y;
      c[2] += (*rest)[static_cast<std::size_t>(i)].z;
    }
    const double n = static_cast<double>(clusters[k].indices.size());
    std::printf("%s{\"points\":%zu,\"centroid\":[%.9g,%.9g,%.9g]}", k ? "," : "", clusters[k].indices.size(),
                c[0] / n, c[1] / n, c[2] / n);
  }
  std::printf("],\"timing_us\":{\"voxel\":%.1f,\"plane\":%.1f,\"cluster\":%.1f,\"total\":%.1f},\"repeats\":%d}\n",
              median(tv), median(tp), median(tc), median(tt), repeat);
  return 0;
}
