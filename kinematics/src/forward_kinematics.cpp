#include "vam/kinematics/forward_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "vam/base/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"
#include "vam/base/parallel.hpp"
#include "forward_circles.hpp"
#include "real_roots.hpp"

namespace vam {
namespace {

using detail::ReadingCircles;

// The eliminant is a trigonometric polynomial of degree three in phi
// (docs/forward-kinematics.md), so seven equally spaced samples give it exactly.
constexpr int kSamples = 7;

struct SampleTable {
    // cos and sin of k * theta_j, theta_j = 2 pi j / 7, for k = 0..3.
    std::array<std::array<double, kSamples>, 4> cos_k{}, sin_k{};
    // (1 + i t)^(3 + k) (1 - i t)^(3 - k), k = 0..3, coefficients of t^0 .. t^6: with
    // psi = 2 atan t, (1 + t^2)^3 e^(i k psi) is this polynomial.
    std::array<std::array<std::complex<double>, 7>, 4> half_angle{};
};

const SampleTable& sample_table() {
    static const SampleTable table = [] {
        SampleTable t;
        for (int k = 0; k < 4; ++k)
            for (int j = 0; j < kSamples; ++j) {
                const double a = 2.0 * kPi * k * j / kSamples;
                t.cos_k[k][j] = std::cos(a);
                t.sin_k[k][j] = std::sin(a);
            }
        for (int k = 0; k < 4; ++k) {
            std::array<std::complex<double>, 7> p{};
            p[0] = 1.0;
            int degree = 0;
            auto times = [&](std::complex<double> root_coefficient) {  // p *= (1 + root_coefficient t)
                for (int n = degree + 1; n >= 1; --n) p[n] += root_coefficient * p[n - 1];
                ++degree;
            };
            for (int m = 0; m < 3 + k; ++m) times({0.0, 1.0});
            for (int m = 0; m < 3 - k; ++m) times({0.0, -1.0});
            t.half_angle[k] = p;
        }
        return t;
    }();
    return table;
}

// Legs 2 and 3 minus leg 1 are linear in P: G P = b, with G's rows g_i = w_i - w_1 and
// w_i = R c_i - M_i. By Cramer P = (X, Y) / D, and leg 1's equation times D^2 is
// F = X^2 + Y^2 + 2 D (X w_1x + Y w_1y) + k_1 D^2, k_i = |w_i|^2 - r_i^2.
struct Eliminant {
    double f = 0.0;      // F(phi)
    double scale = 0.0;  // the sum of its terms' magnitudes: its rounding scale
    double d = 0.0, x = 0.0, y = 0.0;
    Vec2 g2, g3, w1;
    double b2 = 0.0, b3 = 0.0, k1 = 0.0;
};

Eliminant eliminate(const Geometry& g, const ReadingCircles& k, double c, double s) {
    std::array<Vec2, 3> w;
    std::array<double, 3> kk{};
    for (int i = 0; i < 3; ++i) {
        const Vec2& p = g.platform_points[i];
        w[i] = Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y()) - k.center[i];
        kk[i] = w[i].squaredNorm() - k.radius_sq[i];
    }
    Eliminant e;
    e.g2 = w[1] - w[0];
    e.g3 = w[2] - w[0];
    e.w1 = w[0];
    e.k1 = kk[0];
    e.b2 = 0.5 * (kk[0] - kk[1]);
    e.b3 = 0.5 * (kk[0] - kk[2]);
    e.d = e.g2.x() * e.g3.y() - e.g2.y() * e.g3.x();
    e.x = e.b2 * e.g3.y() - e.b3 * e.g2.y();
    e.y = e.g2.x() * e.b3 - e.g3.x() * e.b2;
    const double cross_term = 2.0 * e.d * (e.x * w[0].x() + e.y * w[0].y());
    const double last = kk[0] * e.d * e.d;
    e.f = e.x * e.x + e.y * e.y + cross_term + last;
    e.scale = e.x * e.x + e.y * e.y + std::abs(cross_term) + std::abs(last);
    return e;
}

// The positions P at orientation phi: (X, Y) / D, or, where D vanishes (legs 2 and 3
// give one line), the line's points on leg 1's circle. Returns their count (0-2).
int positions_at(const Eliminant& e, std::array<Vec2, 2>& out) {
    const double gn = e.g2.norm() * e.g3.norm();
    if (std::abs(e.d) > 1e-9 * gn) {
        out[0] = Vec2(e.x / e.d, e.y / e.d);
        return 1;
    }
    // g P = b along the longer row; P = P0 + lambda n, n perpendicular to g, into
    // |P|^2 + 2 P.w_1 + k_1 = 0.
    const bool use2 = e.g2.squaredNorm() >= e.g3.squaredNorm();
    const Vec2 gv = use2 ? e.g2 : e.g3;
    const double b = use2 ? e.b2 : e.b3;
    const double gg = gv.squaredNorm();
    if (!(gg > 0.0)) return 0;
    const Vec2 p0 = gv * (b / gg);
    const Vec2 n = Vec2(-gv.y(), gv.x()) / std::sqrt(gg);
    const double hb = n.dot(p0 + e.w1);  // lambda^2 + 2 hb lambda + c0 = 0
    const double c0 = p0.squaredNorm() + 2.0 * p0.dot(e.w1) + e.k1;
    const double disc = hb * hb - c0;
    if (disc < 0.0) return 0;
    const double r = std::sqrt(disc);
    out[0] = p0 + (-hb + r) * n;
    out[1] = p0 + (-hb - r) * n;
    return r > 0.0 ? 2 : 1;
}

// Near a critical point phi_c of p whose value is within p's error of zero, two roots
// may lie closer than p separates them. F itself is evaluated there with the rounding
// of its own terms only: s F is minimised over phi_c +- w by golden section (s the sign
// of F at both ends) and, where it goes below zero, its two roots are bisected.
// Returns how many (0 or 2) it found.
int flat_pair(const Geometry& g, const ReadingCircles& k, double phi_c, std::array<double, 2>& out) {
    auto f = [&](double phi) { return eliminate(g, k, std::cos(phi), std::sin(phi)).f; };
    const double w = 1e-5;
    double a = phi_c - w, b = phi_c + w;
    const double fa = f(a), fb = f(b);
    if ((fa < 0.0) != (fb < 0.0) || fa == 0.0 || fb == 0.0) return 0;  // one simple root: p found it
    const double s = fa < 0.0 ? -1.0 : 1.0;
    double lo = a, hi = b;
    for (int it = 0; it < 60; ++it) {
        const double x1 = lo + 0.381966 * (hi - lo), x2 = lo + 0.618034 * (hi - lo);
        if (s * f(x1) < s * f(x2)) hi = x2;
        else lo = x1;
    }
    const double m = 0.5 * (lo + hi);
    if (!(s * f(m) < 0.0)) return 0;
    auto bisect = [&](double x, double y) {  // s F(x) > 0 > s F(y)
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (x + y);
            (s * f(mid) > 0.0 ? x : y) = mid;
        }
        return 0.5 * (x + y);
    };
    out[0] = bisect(a, m);
    out[1] = bisect(b, m);
    return 2;
}

void fill_indices(const Mechanism& m, const Reading& reading, const Posture& posture, const IndexOptions& index,
                  ForwardSolution& s) {
    s.inv_kappa = inverse_condition_number(m, posture, reading.mode, index);
    s.psi_deg = transmission_angle(m, posture, reading.mode);
    s.parallel_singularity = singularity_report(m, posture, reading.mode, m.characteristic_length()).parallel;
}

Pose wrapped(Pose p) {
    p.phi = shortest_angle(0.0, p.phi);
    return p;
}

// pose_distance() for poses whose phi are both in (-pi, pi], without its exact remainder.
double wrapped_distance(const Pose& a, const Pose& b, double rho) {
    double dphi = b.phi - a.phi;
    if (dphi > kPi) dphi -= 2.0 * kPi;
    else if (dphi <= -kPi) dphi += 2.0 * kPi;
    const double dx = b.x - a.x, dy = b.y - a.y, da = rho * dphi;
    return std::sqrt(dx * dx + dy * dy + da * da);
}

}  // namespace

void Reading::validate() const {
    static const char* const names[3] = {"q1", "q2", "q3"};
    for (int i = 0; i < 3; ++i) require_finite(names[i], q[i]);
}

Reading Reading::from(int mode_number, const std::array<double, 3>& q) {
    if (mode_number < 1 || mode_number > 8)
        throw_invalid("mode", "must be 1 to 8 (Table 1), got " + std::to_string(mode_number));
    Reading r{ActuatingMode::from_number(mode_number), q};
    r.validate();
    return r;
}

void ForwardOptions::validate() const {
    require_finite("tolerance", tolerance);
    if (!(tolerance > 0.0 && tolerance <= 1e-3)) throw_invalid("tolerance", "must lie in (0, 1e-3] radians");
    require_finite("merge_distance", merge_distance);
    if (!(merge_distance >= 0.0 && merge_distance <= 1e-3)) throw_invalid("merge_distance", "must lie in [0, 1e-3]");
    require_finite("singularity_threshold", singularity_threshold);
    if (!(singularity_threshold >= 0.0 && singularity_threshold <= 1.0))
        throw_invalid("singularity_threshold", "must lie in [0, 1]");
    index.validate();
}

std::optional<ForwardSolution> forward_solution(const Mechanism& mechanism, const Reading& reading, const Pose& pose,
                                                const WorkingMode& working_mode, const IndexOptions& index) {
    reading.validate();
    Posture posture;
    ForwardSolution s;
    if (!detail::reproduces(mechanism, reading, pose, working_mode, kPi, posture, s.residual)) return std::nullopt;
    s.pose = pose;
    s.working_mode = working_mode;
    fill_indices(mechanism, reading, posture, index, s);
    return s;
}

ForwardResult forward_kinematics(const Mechanism& mechanism, ActuatingMode mode, const std::array<double, 3>& q,
                                 const ForwardOptions& options) {
    return forward_kinematics(mechanism, Reading{mode, q}, options);
}

ForwardResult forward_kinematics(const Mechanism& mechanism, const Reading& reading, const ForwardOptions& options) {
    reading.validate();
    options.validate();
    const Geometry& g = mechanism.geometry();
    const double rho = mechanism.characteristic_length();
    const ReadingCircles circles = detail::reading_circles(g, reading);
    const SampleTable& table = sample_table();
    ForwardResult result;

    // F at theta_j = 2 pi j / 7 and its harmonics c_k = (1/7) sum_j F_j e^(-i k theta_j).
    std::array<double, kSamples> f{};
    double fmax = 0.0, scale = 0.0;
    int jmax = 0;
    for (int j = 0; j < kSamples; ++j) {
        const Eliminant e = eliminate(g, circles, table.cos_k[1][j], table.sin_k[1][j]);
        f[j] = e.f;
        scale = std::max(scale, e.scale);
        if (std::abs(e.f) > fmax) {
            fmax = std::abs(e.f);
            jmax = j;
        }
    }
    if (!(fmax > 1e-13 * scale)) {  // F vanishes identically: a continuum of poses
        result.degenerate = true;
        return result;
    }
    std::array<std::complex<double>, 4> harmonic{};
    for (int k = 0; k < 4; ++k) {
        for (int j = 0; j < kSamples; ++j) harmonic[k] += f[j] * std::complex<double>(table.cos_k[k][j], -table.sin_k[k][j]);
        harmonic[k] /= double(kSamples);
    }
    // With phi = beta + 2 atan t and beta = theta_jmax - pi, p(t) = (1 + t^2)^3 F(phi)
    // has the largest sample |F(theta_jmax)| as its leading coefficient, so its roots
    // are bounded and phi = beta + pi (t infinite) is no root.
    const double beta = 2.0 * kPi * jmax / kSamples - kPi;
    std::array<double, 7> p{};
    for (int k = 0; k < 4; ++k) {
        const double sign = (k % 2) ? -1.0 : 1.0;  // e^(i k beta) = (-1)^k e^(i k theta_jmax)
        const std::complex<double> dk =
            harmonic[k] * std::complex<double>(sign * table.cos_k[k][jmax], sign * table.sin_k[k][jmax]);
        for (int n = 0; n < 7; ++n) p[n] += (k == 0 ? 1.0 : 2.0) * (dk * table.half_angle[k][n]).real();
    }
    const double lead = p[6];
    double bound = 0.0;
    for (int n = 0; n < 6; ++n) {
        p[n] /= lead;
        bound = std::max(bound, std::abs(p[n]));
    }
    p[6] = 1.0;
    bound += 1.0;  // Cauchy's bound on the roots of a monic polynomial

    std::array<double, detail::kMaxRootDegree> roots{}, crits{}, crit_values{};
    int crit_count = 0;
    const int root_count =
        detail::real_roots(p.data(), 6, -bound, bound, roots.data(), crits.data(), crit_values.data(), &crit_count);

    // Candidate orientations: the roots, and the pairs found on the eliminant itself
    // where a critical point of p lies within its coefficients' error of zero (the
    // samples' rounding, carried through p(t) = (1 + t^2)^3 F / F_max).
    std::array<double, detail::kMaxRootDegree * 3> candidates{};
    std::array<bool, detail::kMaxRootDegree * 3> paired{};
    int candidate_count = 0;
    for (int r = 0; r < root_count; ++r) candidates[candidate_count++] = beta + 2.0 * std::atan(roots[r]);
    const double coefficient_error = 64.0 * 2.2e-16 * scale / fmax;
    for (int c = 0; c < crit_count; ++c) {
        const double t2 = 1.0 + crits[c] * crits[c];
        if (!(std::abs(crit_values[c]) <= coefficient_error * t2 * t2 * t2)) continue;
        std::array<double, 2> pair{};
        const int n = flat_pair(g, circles, beta + 2.0 * std::atan(crits[c]), pair);
        for (int k = 0; k < n; ++k) {
            paired[candidate_count] = true;
            candidates[candidate_count++] = pair[k];
        }
    }

    // Each candidate with its one or two positions, polished and checked.
    std::array<ForwardSolution, 2 * 3 * detail::kMaxRootDegree> found;
    int found_count = 0;
    for (int r = 0; r < candidate_count; ++r) {
        const bool flat = paired[r];
        const double phi = candidates[r];
        const Eliminant e = eliminate(g, circles, std::cos(phi), std::sin(phi));
        std::array<Vec2, 2> positions;
        const int n = positions_at(e, positions);
        for (int k = 0; k < n; ++k) {
            Pose pose{positions[k].x(), positions[k].y(), phi};
            Eigen::Matrix3d inverse;
            double last_step = 0.0;
            if (detail::newton_on_circles(g, circles, rho, pose, 12, 1e-13, inverse, last_step) ==
                detail::NewtonOutcome::Failed)
                continue;
            pose = wrapped(pose);
            const WorkingMode w = detail::working_mode_on_circles(g, reading, circles, pose);
            Posture posture;
            ForwardSolution s;
            if (!detail::reproduces(mechanism, reading, pose, w, options.tolerance, posture, s.residual)) continue;
            s.pose = pose;
            s.working_mode = w;
            // One pose found twice is one solution: keep the better polished.
            bool merged = false;
            for (int m = 0; m < found_count && !merged; ++m) {
                if (wrapped_distance(found[m].pose, pose, rho) <= options.merge_distance * rho) {
                    merged = true;
                    if (s.residual < found[m].residual) found[m] = s;
                }
            }
            if (merged || flat) ++result.merged_roots;  // a pair closer than p separates: near a double root
            if (merged) continue;
            fill_indices(mechanism, reading, posture, options.index, s);
            found[found_count++] = s;
        }
    }
    std::sort(found.begin(), found.begin() + found_count,
              [](const ForwardSolution& a, const ForwardSolution& b) { return a.pose.phi < b.pose.phi; });
    for (int m = 0; m < found_count; ++m) {
        if (options.working_mode && !(found[m].working_mode == *options.working_mode)) continue;
        result.solutions.push_back(found[m]);
    }
    for (std::size_t a = 0; a < result.solutions.size(); ++a) {
        result.min_parallel_singularity =
            std::min(result.min_parallel_singularity, result.solutions[a].parallel_singularity);
        for (std::size_t b = a + 1; b < result.solutions.size(); ++b)
            result.min_separation = std::min(
                result.min_separation, wrapped_distance(result.solutions[a].pose, result.solutions[b].pose, rho));
    }
    result.near_singularity =
        result.merged_roots > 0 || result.min_parallel_singularity < options.singularity_threshold;
    return result;
}

ForwardBatch forward_kinematics(const Mechanism& mechanism, const std::vector<Reading>& readings,
                                const ForwardOptions& options, int threads) {
    options.validate();
    for (std::size_t k = 0; k < readings.size(); ++k) {
        try {
            readings[k].validate();
        } catch (const Error& e) {
            throw_invalid("readings[" + std::to_string(k) + "]." + e.field(), e.reason());
        }
    }
    // One contiguous range per worker, each flattened on its own, then joined in order.
    struct Part {
        std::size_t begin = 0;
        ForwardBatch batch;
    };
    std::vector<Part> parts(static_cast<std::size_t>(std::max(1, threads)));
    parallel_for_ranges(readings.size(), threads, 256, [&](std::size_t begin, std::size_t end, int worker) {
        Part& part = parts[static_cast<std::size_t>(worker)];
        part.begin = begin;
        part.batch.offsets.reserve(end - begin);
        for (std::size_t k = begin; k < end; ++k) {
            const ForwardResult r = forward_kinematics(mechanism, readings[k], options);
            part.batch.solutions.insert(part.batch.solutions.end(), r.solutions.begin(), r.solutions.end());
            part.batch.offsets.push_back(r.solutions.size());  // counts, made offsets below
            part.batch.near_singularity.push_back(r.near_singularity ? 1 : 0);
        }
    });
    std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) { return a.begin < b.begin; });
    ForwardBatch batch;
    batch.offsets.reserve(readings.size() + 1);
    batch.near_singularity.reserve(readings.size());
    batch.offsets.push_back(0);
    for (const Part& part : parts) {
        batch.solutions.insert(batch.solutions.end(), part.batch.solutions.begin(), part.batch.solutions.end());
        for (std::size_t count : part.batch.offsets) batch.offsets.push_back(batch.offsets.back() + count);
        batch.near_singularity.insert(batch.near_singularity.end(), part.batch.near_singularity.begin(),
                                      part.batch.near_singularity.end());
    }
    return batch;
}

}  // namespace vam
