#include "robot-agent/look_again.h"

namespace semap::agent {

LookPlan FitLooks(const v1::SuggestLooksResponse& suggested, double budget_m) {
  LookPlan plan;
  for (const v1::LookSuggestion& look : suggested.looks()) {
    const double length = look.approach_m() + look.look_m();
    if (plan.metres + length > budget_m) break;
    plan.metres += length;
    plan.objects.push_back(look.object().object_id());
    for (const v1::Pose2D& p : look.route()) plan.points.emplace_back(p.x(), p.y());
  }
  return plan;
}

absl::StatusOr<LookPlan> PlanLooks(client::ObjectsClient& objects, const std::string& site, const Pose2& from,
                                   double budget_m) {
  v1::SuggestLooksRequest request;
  request.set_site_id(site);
  request.set_max_results(kLooksAsked);
  request.mutable_from()->set_x(from.x);
  request.mutable_from()->set_y(from.y);
  request.mutable_from()->set_theta(from.theta);
  absl::StatusOr<v1::SuggestLooksResponse> suggested = objects.SuggestLooks(request);
  if (!suggested.ok()) return suggested.status();
  return FitLooks(*suggested, budget_m);
}

absl::StatusOr<SimulatedLooks> StartSimulatedLooks(client::ObjectsClient& objects, sim::ScenarioRunner& runner,
                                                   std::size_t run, double share) {
  SimulatedLooks looks;
  looks.budget_m = share * runner.TourLength(run);
  absl::StatusOr<LookPlan> plan = PlanLooks(objects, runner.options().site_id, runner.TourEnd(run), looks.budget_m);
  if (!plan.ok()) return plan.status();
  looks.plan = std::move(*plan);
  if (looks.plan.points.empty()) return looks;
  absl::StatusOr<std::size_t> frames = runner.StartLooks(run, looks.plan.points);
  if (!frames.ok()) return frames.status();
  looks.frames = *frames;
  return looks;
}

}  // namespace semap::agent
