// Surface reconstruction: sampled spheres and tori come back as manifold, oriented surfaces of the
// right topology, close to the analytic surface and through (nearly) all samples; bad input is
// refused with a message naming the problem.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "tessa/errors.h"
#include "tessa/io.h"
#include "tessa/reconstruct.h"
#include "tessa/topology.h"
#include "test_support.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;

// n points spread evenly over the sphere of radius r (the golden-angle spiral), slightly jittered so
// that no four are cospherical by construction.
Eigen::MatrixXd sphere_samples(int n, double r, unsigned seed = 1) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  Eigen::MatrixXd P(n, 3);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * (i + 0.5 + jitter(random))) / n;
    const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i + jitter(random) * 0.1;
    P.row(i) << r * ring * std::cos(phi), r * ring * std::sin(phi), r * z;
    P.row(i) *= r / P.row(i).norm();
  }
  return P;
}

double sphere_distance(const Eigen::Vector3d& x, double r) { return std::abs(x.norm() - r); }

// The torus around z of radii R > r, sampled on a jittered (u, v) grid whose density along u follows
// the local circumference, so that the spacing is about `spacing` everywhere.
Eigen::MatrixXd torus_samples(double R, double r, double spacing, unsigned seed = 2) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  std::vector<Eigen::Vector3d> points;
  const int rings = int(std::ceil(2 * kPi * r / spacing));
  for (int j = 0; j < rings; ++j) {
    const double v = 2 * kPi * (j + jitter(random)) / rings;
    const double radius = R + r * std::cos(v);
    const int around = int(std::ceil(2 * kPi * radius / spacing));
    const double shift = jitter(random);
    for (int i = 0; i < around; ++i) {
      const double u = 2 * kPi * (i + shift + 0.5 * jitter(random)) / around;
      points.emplace_back(radius * std::cos(u), radius * std::sin(u), r * std::sin(v));
    }
  }
  Eigen::MatrixXd P(Eigen::Index(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) P.row(Eigen::Index(i)) = points[i].transpose();
  return P;
}

// The bounding-box diagonal of the torus of radii 1 and 0.4 around z.
const double kTorusDiagonal = std::sqrt(2 * 2.8 * 2.8 + 0.8 * 0.8);

double torus_distance(const Eigen::Vector3d& x, double R, double r) {
  return std::abs(std::hypot(std::hypot(x.x(), x.y()) - R, x.z()) - r);
}

// The largest distance to the analytic surface over points spread on every face.
double max_deviation(const Mesh& mesh, const std::function<double(const Eigen::Vector3d&)>& distance) {
  double worst = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    for (double u : {0.0, 0.25, 1.0 / 3, 0.5})
      for (double v : {0.0, 0.25, 1.0 / 3, 0.5})
        if (u + v <= 1) worst = std::max(worst, distance(a + u * (b - a) + v * (c - a)));
  }
  return worst;
}

// Six times the enclosed volume: positive when the faces are oriented outwards.
double signed_volume(const Mesh& mesh) {
  double volume = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    volume += Eigen::Vector3d(mesh.V.row(mesh.F(f, 0))).dot(
        Eigen::Vector3d(mesh.V.row(mesh.F(f, 1))).cross(Eigen::Vector3d(mesh.V.row(mesh.F(f, 2)))));
  return volume;
}

ReconstructResult run(const Eigen::MatrixXd& P, ReconstructOptions options = {}) {
  PointSet points;
  points.P = P;
  Progress progress;
  return reconstruct(points, options, progress);
}

ReconstructOptions exact_points(ReconstructMethod method = ReconstructMethod::cocone) {
  ReconstructOptions options;
  options.method = method;
  options.preprocess = false;
  return options;
}

void expect_closed_manifold(const ReconstructResult& r, long long genus) {
  const Topology t = mesh_topology(r.mesh.F, r.mesh.V.rows());
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.nonmanifold_vertices, 0);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.components, 1);
  ASSERT_TRUE(t.genus.has_value());
  EXPECT_EQ(*t.genus, genus);
  EXPECT_EQ(r.quality.nonmanifold_edges, 0);
  EXPECT_GT(signed_volume(r.mesh), 0) << "faces are not oriented outwards";
}

TEST(Reconstruct, CoconeSphereIsAWatertightSphereThroughTheSamples) {
  const Eigen::MatrixXd P = sphere_samples(3000, 1.0);
  const ReconstructResult r = run(P, exact_points());
  EXPECT_EQ(r.method, ReconstructMethod::cocone);
  expect_closed_manifold(r, 0);
  EXPECT_GE(r.samples_used, 0.99 * 3000);
  // Chords of triangles of edge ~0.065 sag by ~0.0006; a wrong triangle would be far more.
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return sphere_distance(x, 1.0); }), 0.005);
  // Every vertex is an input sample.
  for (Eigen::Index v = 0; v < r.mesh.V.rows(); ++v)
    EXPECT_NEAR(r.mesh.V.row(v).norm(), 1.0, 1e-12);
  EXPECT_GT(r.quality.q_mean, 0.6);
}

TEST(Reconstruct, CoconeTorusHasGenusOne) {
  const Eigen::MatrixXd P = torus_samples(1.0, 0.4, 0.06);
  const ReconstructResult r = run(P, exact_points());
  expect_closed_manifold(r, 1);
  EXPECT_GE(r.samples_used, 0.99 * P.rows());
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return torus_distance(x, 1.0, 0.4); }), 0.01);
}

TEST(Reconstruct, CrustSphereIsAWatertightSphere) {
  const ReconstructResult r = run(sphere_samples(2000, 2.0), exact_points(ReconstructMethod::crust));
  EXPECT_EQ(r.method, ReconstructMethod::crust);
  expect_closed_manifold(r, 0);
  EXPECT_GE(r.samples_used, 0.99 * 2000);
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return sphere_distance(x, 2.0); }), 0.01);
}

TEST(Reconstruct, CrustTorusHasGenusOne) {
  const Eigen::MatrixXd P = torus_samples(1.0, 0.4, 0.06);
  const ReconstructResult r = run(P, exact_points(ReconstructMethod::crust));
  expect_closed_manifold(r, 1);
  EXPECT_GE(r.samples_used, 0.99 * P.rows());
}

TEST(Reconstruct, AdvancingFrontInterpolatesTheSphere) {
  const ReconstructResult r = run(sphere_samples(2000, 1.0), exact_points(ReconstructMethod::advancing_front));
  EXPECT_EQ(r.method, ReconstructMethod::advancing_front);
  EXPECT_EQ(r.quality.nonmanifold_edges, 0);
  EXPECT_GE(r.samples_used, 0.99 * 2000);
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return sphere_distance(x, 1.0); }), 0.01);
}

TEST(Reconstruct, PoissonApproximatesTheSphereWithEstimatedNormals) {
  ReconstructOptions options;
  options.method = ReconstructMethod::poisson;
  const ReconstructResult r = run(sphere_samples(3000, 1.0), options);
  EXPECT_EQ(r.method, ReconstructMethod::poisson);
  EXPECT_TRUE(r.preprocessing.normals_estimated);
  EXPECT_EQ(r.samples_used, -1);  // approximating: no sample is a vertex by design
  EXPECT_EQ(r.quality.boundary_loops, 0);
  EXPECT_EQ(r.quality.components, 1);
  // CGAL's default mesh criteria allow 0.375 average spacings (here ~0.065) from the implicit surface.
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return sphere_distance(x, 1.0); }), 0.04);
}

TEST(Reconstruct, PoissonOnFewPointsIsNeverEmptyHanded) {
  // 162 points: CGAL's surface mesher sometimes finds no facet at all on so few (which facets it
  // finds depends on memory addresses, not only on the points): that must be an InputError, never
  // an empty mesh or a crash in the export.
  ReconstructOptions options;
  options.method = ReconstructMethod::poisson;
  const Eigen::MatrixXd P = sphere_samples(162, 1.0);
  for (int run_index = 0; run_index < 4; ++run_index) {
    try {
      const ReconstructResult r = run(P, options);
      EXPECT_GT(r.mesh.F.rows(), 0);
      EXPECT_EQ(r.mesh.F.maxCoeff(), r.mesh.V.rows() - 1);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("no surface"), std::string::npos) << e.what();
    }
  }
}

TEST(Reconstruct, PoissonRefusesWhatItCannotReconstruct) {
  ReconstructOptions options;
  options.method = ReconstructMethod::poisson;
  // Too few points to estimate normals from (they were read past the end before).
  test::expect_input_error([&] { run(sphere_samples(12, 1.0), options); }, "needs a normal per point");
  // Points in one plane, or in one plane once a stray point is removed as an outlier.
  Eigen::MatrixXd plane(401, 3);
  for (int i = 0; i < 400; ++i) plane.row(i) << i % 20, i / 20, 0;
  plane.row(400) << 9.5, 9.5, 3;
  test::expect_input_error([&] { run(plane.topRows(400), options); }, "coplanar");
  test::expect_input_error([&] { run(plane, options); }, "coplanar");
  // A torus whose tube is too thin for the samples to give consistent normals: the mesher refined
  // spurious sheets for minutes and gigabytes.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> angle(0, 2 * kPi);
  Eigen::MatrixXd torus(1000, 3);
  for (Eigen::Index i = 0; i < torus.rows(); ++i) {
    const double u = angle(random), v = angle(random);
    torus.row(i) << (1 + 0.01 * std::cos(v)) * std::cos(u), (1 + 0.01 * std::cos(v)) * std::sin(u), 0.01 * std::sin(v);
  }
  test::expect_input_error([&] { run(torus, exact_points(ReconstructMethod::poisson)); }, "vertices a point");
}

TEST(Reconstruct, AdvancingFrontWorksAtAnyScale) {
  // CGAL's Advancing Front has absolute tolerances: it found no surface in a sphere of radius 1e-12.
  for (const double radius : {1e-12, 1e9}) {
    const ReconstructResult r = run(sphere_samples(500, radius), exact_points(ReconstructMethod::advancing_front));
    EXPECT_EQ(r.quality.nonmanifold_edges, 0) << radius;
    EXPECT_GE(r.samples_used, 0.99 * 500) << radius;
    EXPECT_LT(max_deviation(r.mesh, [&](const Eigen::Vector3d& x) { return sphere_distance(x, radius); }), 0.02 * radius);
  }
}

TEST(Reconstruct, OpenSurfaceKeepsItsBoundary) {
  // A spherical cap of about 100°: the rim must stay a boundary, not be capped over.
  const Eigen::MatrixXd all = sphere_samples(4000, 1.0);
  std::vector<int> kept;
  for (Eigen::Index i = 0; i < all.rows(); ++i)
    if (all(i, 2) > 0.2) kept.push_back(int(i));
  Eigen::MatrixXd cap(Eigen::Index(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) cap.row(Eigen::Index(i)) = all.row(kept[i]);
  const ReconstructResult r = run(cap, exact_points());
  const Topology t = mesh_topology(r.mesh.F, r.mesh.V.rows());
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.nonmanifold_vertices, 0);
  EXPECT_EQ(t.boundary_loops, 1);
  EXPECT_EQ(t.components, 1);
  EXPECT_GE(r.samples_used, 0.99 * cap.rows());
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return sphere_distance(x, 1.0); }), 0.01);
}

TEST(Reconstruct, StrayPointsInOpeningsAreNotJoinedToTheirRims) {
  // An open tube of radius 1 and length 3 sampled every 0.1, with a stray point (as a scan's outliers
  // put there) in each opening: at the centre of one, half-way to the rim just outside the other. A
  // stray point's own spacing is its distance to the rim, so only its neighbours' spacing tells that
  // the fan joining it to the rim bridges a gap.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const double spacing = 0.1, length = 3;
  const int around = int(std::ceil(2 * kPi / spacing)), rings = int(std::ceil(length / spacing));
  std::vector<Eigen::Vector3d> points;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < around; ++i) {
      const double u = 2 * kPi * (i + (j % 2) * 0.5 + jitter(random)) / around;
      const double z = (j + (j > 0 && j < rings ? jitter(random) : 0)) * length / rings;
      points.emplace_back(std::cos(u), std::sin(u), z);
    }
  const std::vector<Eigen::Vector3d> strays{{0, 0, 0}, {0.5, 0, length + 0.05}};
  Eigen::MatrixXd P(Eigen::Index(points.size() + strays.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) P.row(Eigen::Index(i)) = points[i].transpose();
  for (size_t i = 0; i < strays.size(); ++i) P.row(Eigen::Index(points.size() + i)) = strays[i].transpose();

  const ReconstructResult r = run(P, exact_points());
  for (Eigen::Index v = 0; v < r.mesh.V.rows(); ++v)
    for (const Eigen::Vector3d& stray : strays)
      EXPECT_GT((r.mesh.V.row(v).transpose() - stray).norm(), 1e-9) << "a stray point is a vertex";
  const Topology t = mesh_topology(r.mesh.F, r.mesh.V.rows());
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.nonmanifold_vertices, 0);
  EXPECT_EQ(t.boundary_loops, 2);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(r.samples_used, (long long)points.size());
}

TEST(Reconstruct, HoleClosingMakesASampledGapWatertight) {
  // A sphere with a small hole (a cap of ~3 spacings removed): closed by default, open when
  // holes are not closed.
  const Eigen::MatrixXd all = sphere_samples(3000, 1.0);
  std::vector<int> kept;
  for (Eigen::Index i = 0; i < all.rows(); ++i)
    if (all(i, 2) < 0.995) kept.push_back(int(i));
  Eigen::MatrixXd P(Eigen::Index(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) P.row(Eigen::Index(i)) = all.row(kept[i]);
  ASSERT_LT(P.rows(), all.rows() - 3);
  ReconstructOptions options = exact_points();
  options.max_hole_size = 0;
  expect_closed_manifold(run(P, options), 0);
  options.close_holes = false;
  options.gap_ratio = 1.5;
  const ReconstructResult open = run(P, options);
  EXPECT_GE(open.quality.boundary_loops, 1);
  EXPECT_EQ(open.quality.nonmanifold_edges, 0);
}

TEST(Reconstruct, PreprocessingRemovesFarOutliersAndDuplicates) {
  Eigen::MatrixXd sphere = sphere_samples(3000, 1.0);
  Eigen::MatrixXd P(sphere.rows() + 40, 3);
  P.topRows(sphere.rows()) = sphere;
  P.middleRows(sphere.rows(), 20) = sphere.topRows(20);  // exact duplicates
  std::mt19937 random(5);
  std::uniform_real_distribution<double> far(-50, 50);
  for (int i = 0; i < 20; ++i) P.row(sphere.rows() + 20 + i) << far(random) + 60, far(random), far(random);
  const ReconstructResult r = run(P, ReconstructOptions());
  EXPECT_EQ(r.preprocessing.input_points, P.rows());
  EXPECT_EQ(r.preprocessing.duplicates_removed, 20);
  EXPECT_GE(r.preprocessing.outliers_removed, 20);
  EXPECT_LE(r.preprocessing.outliers_removed, 30);
  expect_closed_manifold(r, 0);
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return sphere_distance(x, 1.0); }), 0.01);
}

TEST(Reconstruct, NoisySphereIsSmoothedAndWatertight) {
  Eigen::MatrixXd P = sphere_samples(4000, 1.0);
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.01);  // a third of the spacing
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (int k = 0; k < 3; ++k) P(i, k) += noise(random);
  const ReconstructResult r = run(P, ReconstructOptions());
  EXPECT_GT(r.preprocessing.noise, PreprocessOptions().noise_threshold);
  EXPECT_GT(r.preprocessing.smoothed_with, 0);
  expect_closed_manifold(r, 0);
  // Raw samples deviate by up to ~0.04; smoothed ones much less.
  EXPECT_LT(max_deviation(r.mesh, [](const Eigen::Vector3d& x) { return sphere_distance(x, 1.0); }), 0.025);
}

// The torus of torus_samples(1, 0.4, spacing) as a scan: Gaussian noise of σ = 0.2% of its
// bounding-box diagonal on every sample, and 5% more points uniform in its bounding box.
Eigen::MatrixXd noisy_torus_scan(double spacing, unsigned seed) {
  const Eigen::MatrixXd samples = torus_samples(1.0, 0.4, spacing);
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 0.002 * kTorusDiagonal);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Index n = samples.rows(), stray = n / 20;
  Eigen::MatrixXd P(n + stray, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) P(i, k) = samples(i, k) + noise(random);
  for (Eigen::Index i = n; i < n + stray; ++i) P.row(i) << 1.4 * unit(random), 1.4 * unit(random), 0.4 * unit(random);
  return P;
}

// Mesh to torus, in % of the diagonal.
double torus_deviation_pct(const Mesh& mesh) {
  return 100 * max_deviation(mesh, [](const Eigen::Vector3d& x) { return torus_distance(x, 1.0, 0.4); }) / kTorusDiagonal;
}

TEST(Reconstruct, NoiseOnCoarseSamplesIsSmoothed) {
  // Noise of a tenth of the spacing: the estimate over 16 neighbours took it for curvature.
  const ReconstructResult r = run(noisy_torus_scan(0.08, 1), ReconstructOptions());
  EXPECT_GT(r.preprocessing.noise, PreprocessOptions().noise_threshold);
  EXPECT_GT(r.preprocessing.smoothed_with, 0);
  expect_closed_manifold(r, 1);
  EXPECT_LT(torus_deviation_pct(r.mesh), 1.0);
}

TEST(Reconstruct, StrayPointsNearTheSurfaceDoNotBecomeSpikes) {
  // Stray points within a spacing or two of the surface pass the outlier test; smoothing pulls them
  // far more than the samples around them, and they are removed (before, seeds 1 and 2 gave meshes
  // 1.2–1.3% of the diagonal off the torus).
  ReconstructOptions options;
  options.preprocessing.smooth_neighbors = 16;
  for (unsigned seed : {1u, 2u, 4u}) {
    const ReconstructResult r = run(noisy_torus_scan(0.08, seed), options);
    expect_closed_manifold(r, 1);
    EXPECT_LT(torus_deviation_pct(r.mesh), 1.0) << "seed " << seed;
  }
}

TEST(Reconstruct, CleanSamplesAreNotSmoothed) {
  const ReconstructResult r = run(sphere_samples(3000, 1.0), ReconstructOptions());
  EXPECT_LT(r.preprocessing.noise, PreprocessOptions().noise_threshold);
  EXPECT_EQ(r.preprocessing.smoothed_with, 0);
  EXPECT_EQ(r.preprocessing.outliers_removed, 0);
}

TEST(Reconstruct, ReportsPhasesAndFields) {
  const ReconstructResult r = run(sphere_samples(1000, 1.0), exact_points());
  std::vector<std::string> phases;
  for (const auto& [name, seconds] : r.seconds) {
    phases.push_back(name);
    EXPECT_GE(seconds, 0);
  }
  for (const char* expected : {"preprocessing", "delaunay", "poles", "cocone", "labeling", "extraction", "report"})
    EXPECT_NE(std::find(phases.begin(), phases.end(), expected), phases.end()) << expected;
  bool has_pct = false;
  for (const auto& [key, value] : reconstruct_fields(r))
    if (key == "pct_samples_used") {
      has_pct = true;
      EXPECT_NEAR(std::get<double>(value), 100.0 * r.samples_used / 1000.0, 1e-9);
    }
  EXPECT_TRUE(has_pct);
  EXPECT_EQ(r.quality.vertices, r.mesh.V.rows());
  EXPECT_EQ(r.quality.faces, r.mesh.F.rows());
}

TEST(Reconstruct, DeterministicAcrossRunsAndThreadCounts) {
  const Eigen::MatrixXd P = torus_samples(1.0, 0.4, 0.08);
  ReconstructOptions options = exact_points();
  options.threads = 1;
  const ReconstructResult one = run(P, options);
  options.threads = 2;
  const ReconstructResult two = run(P, options);
  const ReconstructResult again = run(P, options);
  EXPECT_EQ(one.mesh.F, two.mesh.F);
  EXPECT_EQ(two.mesh.F, again.mesh.F);
  EXPECT_EQ(one.mesh.V, two.mesh.V);
}

TEST(Reconstruct, PreprocessingIsDeterministicAcrossThreadCounts) {
  const Eigen::MatrixXd P = noisy_torus_scan(0.08, 1);
  ReconstructOptions options;
  options.threads = 1;
  const ReconstructResult one = run(P, options);
  options.threads = 2;
  const ReconstructResult two = run(P, options);
  EXPECT_GT(one.preprocessing.smoothed_with, 0);
  EXPECT_EQ(one.preprocessing.outliers_removed, two.preprocessing.outliers_removed);
  EXPECT_EQ(one.points.P, two.points.P);
  EXPECT_EQ(one.mesh.F, two.mesh.F);
}

TEST(Reconstruct, MethodNames) {
  for (ReconstructMethod m : {ReconstructMethod::cocone, ReconstructMethod::crust, ReconstructMethod::advancing_front,
                              ReconstructMethod::poisson})
    EXPECT_EQ(method_from_name(method_name(m)), m);
  test::expect_input_error([] { method_from_name("marching"); }, "unknown reconstruction method 'marching'");
}

TEST(ReconstructInput, TooFewPoints) {
  Eigen::MatrixXd P(3, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  test::expect_input_error([&] { run(P); }, "at least 4 points");
}

TEST(ReconstructInput, FewerThanFourDistinctPoints) {
  Eigen::MatrixXd P(6, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0;
  test::expect_input_error([&] { run(P); }, "at least 4 distinct points");
}

TEST(ReconstructInput, CoplanarPoints) {
  Eigen::MatrixXd P(100, 3);
  for (int i = 0; i < 100; ++i) P.row(i) << i % 10, i / 10, 0.0;
  test::expect_input_error([&] { run(P, exact_points()); }, "coplanar");
}

TEST(ReconstructInput, CollinearPoints) {
  Eigen::MatrixXd P(50, 3);
  for (int i = 0; i < 50; ++i) P.row(i) << i, 2.0 * i, -i;
  test::expect_input_error([&] { run(P, exact_points()); }, "collinear");
}

TEST(ReconstructInput, AllPointsEqual) {
  const Eigen::MatrixXd P = Eigen::MatrixXd::Ones(20, 3);
  test::expect_input_error([&] { run(P, exact_points()); }, "at least 4 distinct points");
}

TEST(ReconstructInput, NanCoordinate) {
  Eigen::MatrixXd P = sphere_samples(100, 1.0);
  P(17, 1) = std::numeric_limits<double>::quiet_NaN();
  test::expect_input_error([&] { run(P); }, "point 17");
}

TEST(ReconstructInput, NormalsOfTheWrongShape) {
  PointSet points;
  points.P = sphere_samples(100, 1.0);
  points.N = Eigen::MatrixXd::Zero(99, 3);
  Progress progress;
  test::expect_input_error([&] { reconstruct(points, {}, progress); }, "normals must be 100");
}

TEST(ReconstructInput, RefusedUpFrontWhenMemoryIsShort) {
  ReconstructOptions options = exact_points();
  options.max_memory_bytes = 1e6;
  test::expect_input_error([&] { run(sphere_samples(5000, 1.0), options); }, "of memory");
  EXPECT_GT(reconstruct_memory_bytes(10'000'000, ReconstructMethod::cocone), 1e10);
}

// n points drawn at random on the torus of radii 1 and 0.4 around z.
Eigen::MatrixXd random_torus_samples(int n) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> angle(0, 2 * kPi);
  Eigen::MatrixXd P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double u = angle(random), v = angle(random);
    P.row(i) << (1 + 0.4 * std::cos(v)) * std::cos(u), (1 + 0.4 * std::cos(v)) * std::sin(u), 0.4 * std::sin(v);
  }
  return P;
}

// Random samples of a torus make about 18 Delaunay cells a point, even samples of a sphere about 5:
// at 100,000 points both pass the check up front (220 MB), and only the torus's are stopped as their
// triangulation grows (to about 400 MB).
TEST(ReconstructInput, RefusedWhenTheTriangulationOutgrowsTheMemory) {
  ReconstructOptions options = exact_points();
  options.max_memory_bytes = 3e8;
  test::expect_input_error([&] { run(random_torus_samples(100'000), options); }, "of the points makes");
  expect_closed_manifold(run(sphere_samples(100'000, 1.0), options), 0);
}

// Crust's poles of a torus crowd the tube's axis, and in the triangulation of the samples and their
// poles each of the crowd linked to a ring of samples: 10 million cells for 100,000 random samples,
// refused past 650 MB. Spaced (crust.h), they make about 6.5 cells a point, and the reconstruction
// passes every check within 600 MB.
TEST(ReconstructInput, CrustPolesOfATorusStayWithinTheirMemory) {
  ReconstructOptions options = exact_points(ReconstructMethod::crust);
  options.max_memory_bytes = 6e8;
  const ReconstructResult r = run(random_torus_samples(100'000), options);
  const Topology t = mesh_topology(r.mesh.F, r.mesh.V.rows());
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.components, 1);
  ASSERT_TRUE(t.genus.has_value());
  EXPECT_EQ(*t.genus, 1);
  EXPECT_GT(r.mesh.F.rows(), 199'000);
}

TEST(ReconstructInput, InvalidOptions) {
  ReconstructOptions options;
  options.cocone_angle_deg = 95;
  test::expect_input_error([&] { run(sphere_samples(100, 1.0), options); }, "cocone angle");
  options = ReconstructOptions();
  options.preprocessing.outlier_percent = 150;
  test::expect_input_error([&] { run(sphere_samples(100, 1.0), options); }, "outlier_percent");
}

TEST(ReconstructInput, CancelledThroughProgress) {
  PointSet points;
  points.P = sphere_samples(20000, 1.0);
  Progress progress([](double fraction) { return fraction < 0.3; });
  EXPECT_THROW(reconstruct(points, exact_points(), progress), Cancelled);
}

TEST(PointSetProcessing, DuplicatesWithinTolerance) {
  Eigen::MatrixXd P(5, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 1e-12, 0, 0, 1, 0;
  EXPECT_EQ(without_duplicates(P, 0), (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(without_duplicates(P, 1e-9), (std::vector<int>{0, 1, 4}));
}

TEST(PointSetProcessing, OutlierNearTheSurfaceIsFound) {
  Eigen::MatrixXd P = sphere_samples(3000, 1.0);
  P.row(100) *= 1.08;  // two spacings off the sphere
  Progress progress;
  const std::vector<int> kept = without_outliers(P, 16, 2.0, 10.0, progress);
  EXPECT_EQ(kept.size(), 2999u);
  EXPECT_EQ(std::find(kept.begin(), kept.end(), 100), kept.end());
}

TEST(PointSetProcessing, OutlierRemovalIsCapped) {
  Eigen::MatrixXd P = sphere_samples(1000, 1.0);
  Eigen::MatrixXd with_far(1100, 3);
  with_far.topRows(1000) = P;
  for (int i = 0; i < 100; ++i) with_far.row(1000 + i) << 100.0 + 10 * i, 0, 0;
  Progress progress;
  EXPECT_EQ(without_outliers(with_far, 16, 2.0, 5.0, progress).size(), 1100u - 55u);
}

TEST(PointSetProcessing, CoarselySampledPartIsNotAnOutlier) {
  // The upper half of a sphere sampled with a spacing 4 times finer than the lower half (as scans
  // and decimated meshes are): the coarse half is surface, not a sparse cluster. Within about two
  // coarse spacings of the abrupt seam, the dense half still outnumbers it among the 64 nearest.
  const Eigen::MatrixXd dense = sphere_samples(8000, 1.0, 3), coarse = sphere_samples(500, 1.0, 4);
  std::vector<Eigen::RowVector3d> rows;
  for (Eigen::Index i = 0; i < dense.rows(); ++i)
    if (dense(i, 2) >= 0) rows.push_back(dense.row(i));
  const size_t dense_count = rows.size();
  for (Eigen::Index i = 0; i < coarse.rows(); ++i)
    if (coarse(i, 2) < -0.05) rows.push_back(coarse.row(i));
  Eigen::MatrixXd P(Eigen::Index(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) P.row(Eigen::Index(i)) = rows[i];
  Progress progress;
  const std::vector<int> kept = without_outliers(P, 16, 2.0, 10.0, progress);
  std::vector<uint8_t> is_kept(rows.size(), 0);
  for (int i : kept) is_kept[size_t(i)] = 1;
  int away_from_seam = 0, kept_away_from_seam = 0;
  for (size_t i = dense_count; i < rows.size(); ++i)
    if (rows[i][2] < -0.45) ++away_from_seam, kept_away_from_seam += is_kept[i];
  ASSERT_GT(away_from_seam, 100);
  EXPECT_EQ(kept_away_from_seam, away_from_seam);
  EXPECT_GE(double(kept.size()), 0.97 * double(rows.size()));
}

TEST(PointSetProcessing, PointMovedFarMoreThanItsNeighboursIsDisplaced) {
  const Eigen::MatrixXd before = sphere_samples(3000, 1.0);
  // Every point moves by 0.05 (a neighbourhood moving as a whole is kept), the one at 100 by 0.2.
  Eigen::MatrixXd after = 0.95 * before;
  after.row(100) = 0.8 * before.row(100);
  Progress progress;
  const std::vector<int> kept = without_displaced_points(before, after, 16, 10.0, progress);
  EXPECT_EQ(kept.size(), 2999u);
  EXPECT_EQ(std::find(kept.begin(), kept.end(), 100), kept.end());
  EXPECT_EQ(without_displaced_points(before, before, 16, 10.0, progress).size(), 3000u);
  test::expect_input_error([&] { without_displaced_points(before, after.topRows(10), 16, 10.0, progress); }, "smoothing");
}

TEST(PointSetProcessing, JetSmoothingPullsNoiseTowardsTheSurface) {
  Eigen::MatrixXd P = sphere_samples(4000, 1.0);
  std::mt19937 random(4);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) *= 1.0 + noise(random);
  Progress progress;
  const Eigen::MatrixXd smoothed = jet_smooth(P, 16, progress);
  auto rms = [](const Eigen::MatrixXd& X) {
    double sum = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i) sum += std::pow(X.row(i).norm() - 1.0, 2);
    return std::sqrt(sum / X.rows());
  };
  EXPECT_LT(rms(smoothed), 0.5 * rms(P));
}

TEST(PointSetProcessing, SmoothingMovesPointsAtMostTwiceTheNoise) {
  // Noisy samples of a thin slab (2 × 2 × 0.1): the quadrics of 16 neighbours straddle its rims and
  // would pull the rim points inwards, rounding the slab off, by far more than the noise.
  std::mt19937 random(6);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.004);
  const double half_thickness = 0.05;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 6000; ++i) {
    const double x = unit(random), y = unit(random);
    points.emplace_back(x, y, i % 2 ? half_thickness : -half_thickness);
  }
  for (int i = 0; i < 1600; ++i) {  // the four sides
    const double t = unit(random), z = half_thickness * unit(random);
    const int side = i % 4;
    points.emplace_back(side < 2 ? (side ? 1.0 : -1.0) : t, side < 2 ? t : (side == 2 ? 1.0 : -1.0), z);
  }
  PointSet input;
  input.P.resize(Eigen::Index(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
    input.P.row(Eigen::Index(i)) = points[i].transpose() + Eigen::RowVector3d(noise(random), noise(random), noise(random));
  PreprocessOptions options;
  options.outlier_percent = 0;  // row for row
  options.smooth_neighbors = 16;
  Progress progress;
  const PreprocessResult r = preprocess_points(input, options, progress);
  ASSERT_EQ(r.points.P.rows(), input.P.rows());
  const double limit = 2.0 * estimate_noise(input.P, 8).absolute;
  double largest = 0;
  for (Eigen::Index i = 0; i < input.P.rows(); ++i) largest = std::max(largest, (r.points.P.row(i) - input.P.row(i)).norm());
  EXPECT_LE(largest, limit * (1 + 1e-9));
  const Eigen::MatrixXd unbounded = jet_smooth(input.P, 16, progress);
  double unbounded_largest = 0;
  for (Eigen::Index i = 0; i < input.P.rows(); ++i)
    unbounded_largest = std::max(unbounded_largest, (unbounded.row(i) - input.P.row(i)).norm());
  EXPECT_GT(unbounded_largest, 2 * limit);  // the bound is what holds the rims
}

TEST(PointSetProcessing, NormalsAreOrientedConsistently) {
  const Eigen::MatrixXd P = sphere_samples(2000, 1.0);
  Progress progress;
  const Eigen::MatrixXd N = estimate_normals(P, 18, true, progress);
  int outward = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    EXPECT_NEAR(N.row(i).norm(), 1.0, 1e-9);
    EXPECT_GT(std::abs(N.row(i).dot(P.row(i))), 0.95);
    outward += N.row(i).dot(P.row(i)) > 0;
  }
  EXPECT_TRUE(outward == 0 || outward == P.rows()) << outward << " of " << P.rows() << " point outwards";
}

TEST(PointSetProcessing, GridSimplificationKeepsOnePointPerCell) {
  const Eigen::MatrixXd P = sphere_samples(5000, 1.0);
  const std::vector<int> kept = grid_simplify(P, 0.2);
  EXPECT_LT(kept.size(), 1000u);
  EXPECT_GT(kept.size(), 100u);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
}

TEST(PointSetProcessing, PipelineCarriesNormalsAlong) {
  PointSet points;
  points.P = sphere_samples(1000, 1.0);
  points.N = points.P;
  points.P.conservativeResize(1001, 3);
  points.N.conservativeResize(1001, 3);
  points.P.row(1000) = points.P.row(3);  // a duplicate
  points.N.row(1000) = points.N.row(3);
  Progress progress;
  const PreprocessResult r = preprocess_points(points, {}, progress);
  ASSERT_EQ(r.points.P.rows(), 1000);
  ASSERT_EQ(r.points.N.rows(), 1000);
  for (Eigen::Index i = 0; i < 1000; ++i) EXPECT_NEAR(r.points.N.row(i).dot(r.points.P.row(i)), 1.0, 1e-9);
}

TEST(ReconstructSharedMeshes, SpotVerticesGiveAWatertightGenusZeroMesh) {
  TESSA_SHARED_MESH_OR_SKIP(path, "spot.obj");
  const Mesh spot = read_mesh(path);
  const ReconstructResult r = run(spot.V, exact_points());
  expect_closed_manifold(r, 0);
  EXPECT_GE(r.samples_used, 0.99 * spot.V.rows());
  Progress progress;
  const QualityReport q = quality_report(r.mesh, &spot, {}, progress);
  EXPECT_LT(*q.hausdorff_pct_diag, 0.5);
}

TEST(ReconstructSharedMeshes, ThreeHolesVerticesGiveGenusThree) {
  TESSA_SHARED_MESH_OR_SKIP(path, "3holes.off");
  const Mesh mesh = read_mesh(path);
  const ReconstructResult r = run(mesh.V, exact_points());
  expect_closed_manifold(r, 3);
  EXPECT_GE(r.samples_used, 0.99 * mesh.V.rows());
}

}  // namespace
}  // namespace tessa
