#include "scenario/run_length.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

template <int D>
RunLength expected_run_length(const RunControl& control, const World<D>& world, const Experiment<D>* experiment) {
    if (control.steps >= 0) return {double(control.steps), "simulation.steps"};
    const StepEstimate rule = experiment ? experiment->expected_steps(world) : StepEstimate{};
    if (control.duration < 0) return {rule.steps, rule.keys};
    const double by_duration = control.duration / world.time_step();
    if (rule.steps > 0 && rule.steps < by_duration) return {rule.steps, rule.keys};  // the stop rule comes first
    return {by_duration, "simulation.duration, simulation.time_step"};
}

namespace {

template <int D>
void check(const Scenario& sc, const World<D>& world, const Experiment<D>* experiment) {
    const RunLength length = expected_run_length(sc.control, world, experiment);
    // Within the limit (at most 1e15 < 2^53 steps) t + dt > t holds at every step; beyond it, say whether
    // the time step could even advance the clock.
    if (length.steps <= sc.control.max_steps) return;
    const real dt = world.time_step(), end = length.steps * dt;
    throw InputError(sc.file, length.keys,
                     fmt::format("the run is expected to take {:.3g} steps of {:.4g} s, beyond the limit of {:.3g} steps "
                                 "(simulation.max_steps, at most 1e15: raise it for a run this long){}",
                                 length.steps, dt, sc.control.max_steps,
                                 end + dt == end ? fmt::format("; and the time step cannot advance the clock at the run's end, "
                                                               "t = {:.4g} s: in double precision t + dt == t", end)
                                                 : ""));
}

}  // namespace

void check_run_length(const Scenario& scenario) {
    if (scenario.dimension == 2)
        check(scenario, *std::get<std::unique_ptr<World<2>>>(scenario.world),
              std::get<std::unique_ptr<Experiment<2>>>(scenario.experiment).get());
    else
        check(scenario, *std::get<std::unique_ptr<World<3>>>(scenario.world),
              std::get<std::unique_ptr<Experiment<3>>>(scenario.experiment).get());
}

template RunLength expected_run_length<2>(const RunControl&, const World<2>&, const Experiment<2>*);
template RunLength expected_run_length<3>(const RunControl&, const World<3>&, const Experiment<3>*);

}  // namespace rockdem
