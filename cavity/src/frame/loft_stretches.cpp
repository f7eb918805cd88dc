// reconstruct_frame's loft step: every run of planes lofted and certified on its own (a stretch), with the retries
// and fallbacks that real data needs (frame_steps.hpp).
#include <algorithm>
#include <set>
#include <span>
#include <string>
#include <vtrecon/cavity/refine_sections.hpp>
#include <vtrecon/deadline.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/self_intersections.hpp>

#include "frame/frame_steps.hpp"

namespace vtrecon::detail {
namespace {

// Why a stretch is not certified, in one phrase.
std::string stretch_problem(const Stretch& st) {
  if (!st.loft_error.empty()) return st.loft_error;
  if (st.certification && !st.certification->problems.empty()) return st.certification->problems.front();
  return "no certification";
}

// The refined branching loft of a run: planes inserted where the topology changes (detected like the grid's,
// seeded from the section before), lofted and certified, with planes on which the loft folds dropped again.
void loft_refined(const FrameContext& ctx, std::span<const Section> run, Stretch& st) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  BranchingLoftOptions bo = o.branching;
  bo.certify = false;
  RefineSectionsOptions ro = o.refine;
  ro.min_overlap_fraction = bo.min_overlap_fraction;
  auto detect_between = [&ctx](const Plane& plane, const Section& before) {
    PlaneSlice slice;
    return process_plane(ctx, neighbour_state(before), plane, slice, ctx.options.window_radius_mm);
  };
  auto t0 = FrameClock::now();
  const double detection_before = r.times.slicing + r.times.boundary;
  RefineSectionsResult refined = refine_sections(run, detect_between, ro);
  // The inserted planes' slicing and detection are counted in those stages, the rest is refinement.
  r.times.refine += seconds_since(t0) - (r.times.slicing + r.times.boundary - detection_before);
  RefinedLoftResult rl = loft_refined_sections(refined, bo);
  st.surface = std::move(rl.loft.mesh);
  st.loft_diagnostics = to_json(rl.loft.diagnostics);
  st.loft_diagnostics["refine"] = to_json(refined.diagnostics);
  st.loft_diagnostics["refine"]["dropped_planes"] = rl.dropped_planes;
  r.warnings.insert(r.warnings.end(), rl.warnings.begin(), rl.warnings.end());
  st.certification = std::move(rl.certification);
  r.times.certify += rl.certify_seconds;
}

// Lofts and certifies one run (planes in `excluded` and leaked ones left out); the result is the run's Stretch.
Stretch loft_run(const FrameContext& ctx, const PlaneRun& pr, bool refine, LoftMethod method,
                 const std::set<int>& excluded = {}) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  Stretch st;
  st.first_plane = pr.first;
  st.last_plane = pr.last;
  st.s_begin = r.sections[pr.first].s;
  st.s_end = r.sections[pr.last].s;
  // The run's reconstructed sections; leaked planes inside it (at most max_skipped_planes in a row) are skipped.
  std::vector<Section> kept_sections;
  for (int i = pr.first; i <= pr.last; ++i)
    if (!r.sections[i].polygons.empty() && !excluded.count(i)) kept_sections.push_back(r.sections[i]);
  const std::span<const Section> run(kept_sections);
  o.deadline.check(std::string(refine ? "refinement and " : "") + loft_method_name(method) + " loft of planes " +
                   std::to_string(pr.first) + ".." + std::to_string(pr.last));
  const double outside_loft = r.times.slicing + r.times.boundary + r.times.refine + r.times.certify;
  const auto t0 = FrameClock::now();
  // The sections are our own data: a loft that rejects them is a failed run, reported, not bad user input.
  try {
    if (method == LoftMethod::tube) {
      TubeLoftOptions to = o.tube;
      to.certify = false;
      TubeLoftResult lr = loft_tube(run, to);
      st.surface = std::move(lr.mesh);
      st.loft_diagnostics = to_json(lr.diagnostics);
    } else if (refine) {
      loft_refined(ctx, run, st);
    } else {
      BranchingLoftOptions bo = o.branching;
      bo.certify = false;
      BranchingLoftResult lr = loft_branching(run, bo);
      st.surface = std::move(lr.mesh);
      st.loft_diagnostics = to_json(lr.diagnostics);
    }
  } catch (const TimeLimitError&) {
    throw;  // the frame's time is up: not a failed loft
  } catch (const Error& e) {
    st.loft_error = std::string(loft_method_name(method)) + " loft failed: " + e.what();
    st.surface = TriMesh{};
  }
  // What the refinement spent detecting, refining and certifying is counted in those stages.
  r.times.loft +=
      seconds_since(t0) - (r.times.slicing + r.times.boundary + r.times.refine + r.times.certify - outside_loft);
  if (st.loft_error.empty() && !st.certification) {
    o.deadline.check("certification of the loft of planes " + std::to_string(pr.first) + ".." + std::to_string(pr.last));
    const auto t1 = FrameClock::now();
    st.certification = check_surface(st.surface);
    r.times.certify += seconds_since(t1);
  }
  return st;
}

// The planes next to the strips of a tube loft where it self-intersects (never the run's ends).
std::set<int> planes_at_folds(const FrameContext& ctx, const PlaneRun& pr, const std::set<int>& excluded,
                              const Stretch& st) {
  const FrameResult& r = ctx.result;
  std::vector<int> planes;  // the run's lofted planes, in loft order
  for (int i = pr.first; i <= pr.last; ++i)
    if (!r.sections[i].polygons.empty() && !excluded.count(i)) planes.push_back(i);
  const int strips = static_cast<int>(planes.size()) - 1, faces_per_strip = 2 * ctx.options.tube.samples;
  std::set<int> add;
  for (const auto& [f, g] : find_self_intersections(st.surface))
    for (int face : {f, g}) {
      const int k = face / faces_per_strip;
      if (k >= strips) continue;  // a cap
      for (int p : {planes[k], planes[k + 1]})
        if (p != pr.first && p != pr.last) add.insert(p);
    }
  return add;
}

// The tube loft of a run; where it folds (a main polygon with thin necks next to a simple one), the sections on
// either side of the folding strips are left out and the tube lofted again, as leaked planes are (never more than
// max_skipped_planes in a row, never the run's ends), up to 4 rounds. The planes left out are named.
Stretch loft_tube_dropping_folds(const FrameContext& ctx, const PlaneRun& pr) {
  FrameResult& r = ctx.result;
  std::set<int> excluded;
  Stretch st = loft_run(ctx, pr, false, LoftMethod::tube);
  for (int round = 0; round < 4 && st.loft_error.empty() && !st.certified(); ++round) {
    if (!st.certification || st.certification->check.self_intersections <= 0) break;
    const std::set<int> add = planes_at_folds(ctx, pr, excluded, st);
    std::set<int> next = excluded;
    next.insert(add.begin(), add.end());
    // A gap in the loft no longer than max_skipped_planes, counting the leaked planes in it.
    int run_gap = 0, worst = 0;
    for (int i = pr.first; i <= pr.last; ++i) {
      run_gap = (r.sections[i].polygons.empty() || next.count(i)) ? run_gap + 1 : 0;
      worst = std::max(worst, run_gap);
    }
    if (add.empty() || worst > ctx.options.max_skipped_planes) break;
    Stretch again = loft_run(ctx, pr, false, LoftMethod::tube, next);
    excluded = std::move(next);
    st = std::move(again);
  }
  if (!excluded.empty()) {
    std::string list;
    for (int i : excluded) list += (list.empty() ? "" : ", ") + std::to_string(i);
    st.loft_diagnostics["tube_planes_left_out"] = std::vector<int>(excluded.begin(), excluded.end());
    r.warnings.push_back("tube loft of planes " + std::to_string(pr.first) + ".." + std::to_string(pr.last) +
                         ": planes " + list + " left out where the tube folded" +
                         (st.certified() ? "" : " (still not certified)"));
  }
  return st;
}

// One run with the options' fallbacks. Refinement is an accuracy step: when the refined loft of a run fails
// certification (seen on Badin: a side branch ending on the run's last plane), the run's own sections are lofted
// instead, with a warning. Side branches are where a branching loft fails on real data (a side polygon touching
// the main one across a zero-thickness wall): the run is then lofted as one tube through its main polygons, which
// is certified far more often, with the branches named as left out (branching_fallback_to_tube).
Stretch loft_checked(const FrameContext& ctx, const PlaneRun& pr) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  const std::string planes = std::to_string(pr.first) + ".." + std::to_string(pr.last);
  Stretch st = loft_run(ctx, pr, o.loft == LoftMethod::branching && o.refine_events, o.loft);
  if (!st.certified() && o.loft == LoftMethod::branching && o.refine_events) {
    Stretch plain = loft_run(ctx, pr, false, o.loft);
    if (plain.certified()) {
      r.warnings.push_back("stretch of planes " + planes + ": the refined loft failed certification (" +
                           stretch_problem(st) + "); lofted without inserted planes");
      plain.loft_diagnostics["refine_failed"] = true;
      return plain;
    }
  }
  if (!st.certified() && o.loft == LoftMethod::branching && o.branching_fallback_to_tube) {
    Stretch tube = loft_tube_dropping_folds(ctx, pr);
    if (tube.certified()) {
      r.warnings.push_back("stretch of planes " + planes + ": the branching loft failed certification (" +
                           stretch_problem(st) +
                           "); lofted as one tube through the main polygons, side branches "
                           "left out");
      tube.loft_diagnostics["fallback"] = "tube";
      return tube;
    }
  }
  return st;
}

// A loft that fails on one end section (seen on real data: a hole in the end cap, a side branch ending on it) is
// retried without that end plane, then without the first one; the first certified is kept and the planes given up
// are named. A stretch that still fails is reported as failed, with its first reason.
Stretch loft_trimming_ends(const FrameContext& ctx, const PlaneRun& pr) {
  Stretch st = loft_checked(ctx, pr);
  if (st.certified() || pr.size() <= 2) return st;
  const std::string reason = stretch_problem(st);
  for (const PlaneRun& shorter : {PlaneRun{pr.first, pr.last - 1}, PlaneRun{pr.first + 1, pr.last}}) {
    Stretch retry = loft_checked(ctx, shorter);
    if (!retry.certified()) continue;
    ctx.result.warnings.push_back("stretch of planes " + std::to_string(pr.first) + ".." + std::to_string(pr.last) +
                                  " failed certification (" + reason + "); planes " + std::to_string(shorter.first) +
                                  ".." + std::to_string(shorter.last) + " certified and kept");
    retry.untrimmed_first_plane = pr.first;
    retry.untrimmed_last_plane = pr.last;
    retry.untrimmed_problem = reason;
    return retry;
  }
  return st;
}

}  // namespace

void loft_stretches(const FrameContext& ctx, const std::vector<PlaneRun>& runs) {
  FrameResult& r = ctx.result;
  if (ctx.options.loft == LoftMethod::none) return;
  for (const PlaneRun& pr : runs) {
    r.stretches.push_back(loft_trimming_ends(ctx, pr));
    const Stretch& st = r.stretches.back();
    const PlaneRun kept{st.first_plane, st.last_plane};
    if (r.longest_stretch < 0 ||
        kept.size() > r.stretches[r.longest_stretch].last_plane - r.stretches[r.longest_stretch].first_plane + 1)
      r.longest_stretch = static_cast<int>(r.stretches.size()) - 1;
    if (!st.certified())
      r.warnings.push_back("stretch of planes " + std::to_string(pr.first) + ".." + std::to_string(pr.last) +
                           " not certified: " + stretch_problem(st));
  }
  if (r.longest_stretch >= 0) {
    const Stretch& best = r.stretches[r.longest_stretch];
    r.surface = best.surface;
    r.certification = best.certification;
    r.loft_diagnostics = best.loft_diagnostics;
    r.loft_error = best.loft_error;
  }
}

}  // namespace vtrecon::detail
