// The coupling-instability watch (libs/fsi/src/jitter.cpp): it finds the recorded blow-up of an
// explicit coupling and stays quiet on smooth, growing, impulsive and bounded-jitter loads.
#include "fish/fsi/jitter.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

namespace fish::fsi {
namespace {

// Steps 1..n of a load whose y force is f(step), the other components zero; body 0 of two, body 1
// at a constant load. Returns the step the watch spoke at (0: never) and what it said.
std::pair<int, std::optional<Jitter>> watch(int n, const std::function<double(int)>& fy) {
  JitterWatch w(2);
  for (int k = 1; k <= n; ++k) {
    std::vector<fish_wrench> loads(2, fish_wrench{});
    loads[0].force[1] = fy(k);
    loads[1].force[0] = 0.3;
    if (auto j = w.add(loads)) return {k, j};
  }
  return {0, std::nullopt};
}

// The caudal fin's y force (N) in the first 30 steps of the flexible pufferfish on ib at 8 mm with
// explicit coupling (2026-12-24, the blow-up the reduced CI case had recorded): a 4-step swing
// growing about 4 times each 8 steps.
const std::vector<double> recorded = {
    0.7549895913049878, 1.3080475693170284, -1.0995379920793191, -2.4487076493801183, 0.3420072155026326,
    3.48804691116372,   0.8157852403021225, -4.9095712495608845, -3.5467187228619608, 5.337238969663383,
    7.239365234515118,  -4.80951217417669,  -12.835748291617527, 1.1274807020774757,  18.87607639620189,
    6.392712958683351,  -24.868664073798104, -20.46145639704075, 26.947053647844847,  41.345312219660634,
    -21.258674679517654, -69.99909583194648, 0.2113116377452238, 101.9039818036244,   44.46890278086003,
    -129.79522569449537, -157.86257240327075, 138.9953106182357, 582.3704372720462,   -124.77359507799316};

TEST(FsiJitter, FindsTheRecordedExplicitCouplingBlowUp) {
  const auto [step, j] = watch(30, [](int k) { return recorded[static_cast<std::size_t>(k - 1)]; });
  ASSERT_TRUE(j);
  EXPECT_EQ(step, 26);  // the first step with four windows of 6 and the two before
  EXPECT_EQ(j->body, 0u);
  EXPECT_GT(j->share, 1.0);   // a 4-step swing: second differences about twice the load
  EXPECT_GT(j->growth, 3.375);  // at least 1.5 per window
  EXPECT_EQ(j->steps, 24);
}

TEST(FsiJitter, OddEvenGrowthIsFoundOnce) {
  JitterWatch w(1);
  int spoke = 0;
  for (int k = 1; k <= 100; ++k) {
    std::vector<fish_wrench> loads(1, fish_wrench{});
    loads[0].moment[2] = std::pow(-1.3, k);
    if (w.add(loads)) ++spoke;
  }
  EXPECT_EQ(spoke, 1);
}

// A physical oscillation, even one that grows fast: 500 steps a period (the examples' T/500),
// doubling every period, over 5 periods; and as fast as 12 steps a period.
TEST(FsiJitter, ResolvedOscillationsAreNotJitter) {
  EXPECT_EQ(watch(2500, [](int k) { return std::exp(std::log(2.0) * k / 500.0) * std::sin(2 * M_PI * k / 500.0); }).first, 0);
  EXPECT_EQ(watch(600, [](int k) { return std::exp(0.01 * k) * std::sin(2 * M_PI * k / 12.0); }).first, 0);
}

// A start from rest (the load jumps at the first step, then settles) and bounded step-to-step
// noise on a steady load (a pressure solve's tolerance) do not grow.
TEST(FsiJitter, AnImpulsiveStartAndBoundedNoiseAreNotJitter) {
  EXPECT_EQ(watch(200, [](int k) { return 5.0 + 20.0 * std::exp(-k / 3.0); }).first, 0);
  EXPECT_EQ(watch(400, [](int k) { return 1.0 + 0.7 * ((k % 2) ? 1 : -1) + 0.3 * ((k % 4) < 2 ? 1 : -1); }).first, 0);
  EXPECT_EQ(watch(100, [](int) { return 0.0; }).first, 0);  // no load at all (vacuum)
}

// The Carling eel's second link (the example as shipped, steps 1060-1105, t = 4.24-4.42 s: x and
// y force, N/m, and moment, N): a y force passing through zero and growing as the wave comes,
// with spikes in x as its surface crosses grid lines. The watch's first form (windows of 8, the
// load's own growth not asked for) took it for an instability at step 1102.
const std::vector<std::array<double, 3>> eel_link = {
    {5.860653409237735e-06, -0.0014882663577385736, 1.0379244028601447e-05},
    {1.9830859473943765e-05, -0.0014233993223671775, 1.0367995563676695e-05},
    {3.40027432304818e-05, -0.0013902932961554005, 1.0505194020037419e-05},
    {9.772549612552783e-07, -0.0014056651902041154, 1.0559239563042397e-05},
    {1.7003351031844613e-05, -0.00143139486771075, 1.0860421314298291e-05},
    {-2.9242014398591486e-07, -0.0014709971430021797, 1.1312640245037841e-05},
    {0.0008169619729812317, -0.0017192931780452348, 1.2375016042283695e-05},
    {5.164860299306691e-05, -0.0011512247568911187, 9.258546250231807e-06},
    {7.75663529053154e-05, -0.001029273375331191, 8.756484127657585e-06},
    {0.00011668626853249894, -0.0009217896835596537, 8.295818324528353e-06},
    {-0.0011717861944468123, -0.000777143768357877, 6.8060702025537e-06},
    {-0.0008892297308277419, -0.000654357581940644, 3.1909194466035866e-06},
    {0.00016605510787485108, -0.0006207779779975563, 6.914927798237498e-06},
    {0.0001370819498436615, -0.0005840074926824042, 6.771178558530717e-06},
    {0.00010763958648559028, -0.0005274357273825605, 6.618484165421391e-06},
    {5.734075001800313e-05, -0.00042912964794611304, 6.253455085869505e-06},
    {1.778842432858547e-05, -0.000313175531396003, 5.823195955481808e-06},
    {1.6805070061615678e-06, -0.00018018006972053598, 5.339928695567765e-06},
    {-9.479285248642501e-06, -3.6362456726945436e-05, 4.822121892107899e-06},
    {-1.5136546298247798e-05, 6.606569632264433e-05, 4.4897706348778825e-06},
    {-1.3245818677834635e-05, 0.00012628117653643386, 4.349990394595858e-06},
    {-5.4427605591627456e-05, 0.00016786533619594492, 4.076552703821592e-06},
    {-6.305675834225481e-05, 0.00024422624930184523, 3.7618331436161447e-06},
    {-6.862286059786633e-05, 0.000275482268516825, 3.833668900731651e-06},
    {-6.557178779252266e-05, 0.00030637365041736263, 3.912269840892036e-06},
    {-1.8924763158802456e-05, 0.0004246796694283816, 3.364171523777988e-06},
    {0.000763425061823927, 0.0005744436014086735, 1.3156957337053822e-06},
    {0.00010123411378811371, 0.000700237681808913, 1.9205890172843805e-06},
    {0.00012103952700911715, 0.0008362812489060664, 1.2474523239791145e-06},
    {0.00012176487311332686, 6.130653516832137e-05, 9.458607559809849e-06},
    {0.00010245438272115896, 0.0010550446282281169, 4.1202766157400247e-07},
    {7.394031392891124e-05, 0.0008391360881967386, 2.86043597113982e-06},
    {0.00010228670841832323, 0.001361182541051169, -1.6594101310985427e-06},
    {0.00013993146149442775, 0.0014282784314507443, -1.7973753313147089e-06},
    {0.000150132197566134, 0.0015097918040539407, -2.021778371142643e-06},
    {0.00011736538331557612, 0.0015688991619554886, -2.227823752960118e-06},
    {0.0001233913307134754, 0.001697728170290957, -2.717200840943454e-06},
    {0.00011308862749563663, 0.0018437542400775468, -3.3213962173937143e-06},
    {0.00011651763766389446, 0.001975698313268366, -3.8569284812547246e-06},
    {0.00011401857974429848, 0.002021279059662058, -3.795837695018215e-06},
    {0.00013180195832220758, 0.0020654557591899877, -3.790530149713102e-06},
    {-0.0017773282484169512, 0.0022002242276334062, -1.1312493416491431e-05},
    {0.0008340776782057357, 0.0023855141451905692, -6.51713748972736e-06},
    {0.0002318074608908095, 0.002514746255430089, -5.823115972791084e-06},
    {0.00025127591362653036, 0.002649469848535392, -6.402220736792584e-06},
    {0.00019443352358152215, 0.0026749515282777437, -6.356769100761566e-06},};

TEST(FsiJitter, AnEelLinksSpikesAreNotJitter) {
  JitterWatch w(1);
  for (const auto& x : eel_link) {
    std::vector<fish_wrench> loads(1, fish_wrench{});
    loads[0].force[0] = x[0], loads[0].force[1] = x[1], loads[0].moment[2] = x[2];
    EXPECT_FALSE(w.add(loads));
  }
}

TEST(FsiJitter, RejectsWrongSizesAndSettings) {
  JitterWatch w(2);
  EXPECT_THROW(w.add(std::vector<fish_wrench>(3)), std::invalid_argument);
  EXPECT_THROW(JitterWatch(1, 1), std::invalid_argument);
  EXPECT_THROW(JitterWatch(1, 8, 3, 0.5, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace fish::fsi
