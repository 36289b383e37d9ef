// Python bindings of the built-in environments (docs/ALGORITHMS.md §8): aags.Sailing, aags.GridWorld,
// aags.GridTunnel, the textbook environments (aags.FiniteMdp and its subclasses aags.FrozenLake,
// aags.Gambler, aags.RiverSwim, aags.SixArms, aags.CliffWalking, aags.WindyCorridor; states are
// ints), their states, and the episode metrics (aags/env/episode.hpp).
#include <algorithm>
#include <string>
#include <variant>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "aags/env/episode.hpp"
#include "aags/env/factory.hpp"
#include "aags/env/grid_world.hpp"
#include "aags/env/sailing.hpp"
#include "aags/env/textbook.hpp"
#include "aags/error.hpp"
#include "bindings.hpp"

namespace aags::python {
namespace {

// The tunnel of paper Fig. 1 is a GridWorld with a trap; a subclass only so that Python
// sees its own type (isinstance(env, aags.GridWorld) holds too).
class GridTunnel : public GridWorld {
 public:
  explicit GridTunnel(GridWorld grid) : GridWorld(std::move(grid)) {}
};

// One Python type per textbook environment (isinstance(env, aags.FiniteMdp) holds for all),
// as the tunnel's: the C++ type is FiniteMdp for each, so the planners are shared.
template <int Tag>
class TextbookEnvironment : public FiniteMdp {
 public:
  explicit TextbookEnvironment(FiniteMdp mdp) : FiniteMdp(std::move(mdp)) {}
};

template <class Env>
Env make(std::string_view name, const py::kwargs& kwargs) {
  const nlohmann::json config = config_json(py::none(), kwargs, name);
  return std::get<Env>(make_env(name, config));
}

py::tuple cell_tuple(Cell c) { return py::make_tuple(c.x, c.y); }

// ---- SailingState from Python: aags.SailingState(x, y, heading, wind) ---------------------
// wind is the (H, W) field of directions 0..7 indexed [y][x] (as env.wind_field(state) and
// state.to_dict()["wind"] give it), so a trace record rebuilds the state exactly.
SailingState make_sailing_state(int x, int y, int heading, py::handle wind) {
  const py::array_t<long long, py::array::c_style | py::array::forcecast> field =
      py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(wind);
  if (!field || field.ndim() != 2 || field.shape(0) < 1 || field.shape(1) < 1 ||
      field.shape(0) * field.shape(1) > SailingState::kMaxCells) {
    throw_invalid("SailingState wind", py::repr(wind).cast<std::string>(),
                  "expected an (H, W) array of directions 0..7 with 1 <= W*H <= " +
                      std::to_string(SailingState::kMaxCells));
  }
  const int h = static_cast<int>(field.shape(0));
  const int w = static_cast<int>(field.shape(1));
  if (x < 0 || x >= w) throw_invalid("SailingState x", x, "must be in [0, " + std::to_string(w - 1) + "] (wind is " + std::to_string(h) + "x" + std::to_string(w) + ")");
  if (y < 0 || y >= h) throw_invalid("SailingState y", y, "must be in [0, " + std::to_string(h - 1) + "] (wind is " + std::to_string(h) + "x" + std::to_string(w) + ")");
  if (heading < 0 || heading > 7) throw_invalid("SailingState heading", heading, "must be in [0, 7]");
  SailingState state(Pose{x, y, heading}, w * h);
  const auto view = field.unchecked<2>();
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const long long direction = view(r, c);
      if (direction < 0 || direction > 7) {
        throw_invalid("SailingState wind[" + std::to_string(r) + "][" + std::to_string(c) + "]", direction,
                      "must be in [0, 7]");
      }
      state.set_wind(r * w + c, static_cast<int>(direction));
    }
  }
  return state;
}

// The wind field of a state as nested lists [y][x], given the grid width (the state does not
// store it): the inverse of make_sailing_state.
py::list wind_rows(const SailingState& state, int width, int height) {
  py::list rows;
  for (int r = 0; r < height; ++r) {
    py::list row;
    for (int c = 0; c < width; ++c) row.append(state.wind(r * width + c));
    rows.append(row);
  }
  return rows;
}

template <class Env>
void check_action(const Env& env, const typename Env::State& state, Action action) {
  const auto actions = env.actions(state);
  if (std::find(actions.begin(), actions.end(), action) != actions.end()) return;
  std::string allowed = "expected one of";
  for (Action a : actions) allowed += " " + std::to_string(a);
  throw_invalid("action", action, allowed);
}

}  // namespace

void check_state(const FiniteMdp& env, const FiniteState& state) {
  if (state.index < 0 || state.index >= env.num_states()) {
    throw_invalid("state", state.index, "expected a state of " + env.name() + " in 0.." + std::to_string(env.num_states() - 1));
  }
}

void check_state(const Sailing& env, const SailingState& state) {
  const SailingConfig& config = env.config();
  const std::string grid = std::to_string(config.width) + "x" + std::to_string(config.height);
  if (state.x() < 0 || state.x() >= config.width || state.y() < 0 || state.y() >= config.height) {
    throw_invalid("state", "(" + std::to_string(state.x()) + ", " + std::to_string(state.y()) + ")",
                  "the position must lie on the environment's " + grid + " grid");
  }
  // Same number of wind cells: a copy holding exactly the environment's cells compares equal.
  SailingState probe(state.pose(), env.cells());
  for (int c = 0; c < env.cells(); ++c) probe.set_wind(c, state.wind(c));
  if (!(probe == state)) throw_invalid("state", "wind field", "must have the environment's " + grid + " cells");
}

namespace {

template <class Env, class State>
void check_env_state(const Env& env, const State& state) {
  if constexpr (std::is_same_v<Env, Sailing> || std::is_same_v<Env, FiniteMdp>) check_state(env, state);
}

// Members every environment has (aags/env/episode.hpp, Environment concept).
template <class Env, class Class>
void bind_environment_members(Class& cls) {
  using State = typename Env::State;
  cls.def("reset", [](const Env& env) { return State(env.initial_state()); }, "The start state of an episode.")
      .def_property_readonly("initial_state", [](const Env& env) { return State(env.initial_state()); })
      .def(
          "actions",
          [](const Env& env, const State& state) {
            check_env_state(env, state);
            const auto actions = env.actions(state);
            return std::vector<Action>(actions.begin(), actions.end());
          },
          py::arg("state"), "The actions available in `state`, as a list of ints.")
      .def(
          "step",
          [](const Env& env, const State& state, Action action, PyRng& rng) {
            check_env_state(env, state);
            check_action(env, state, action);
            Transition<State> t = env.step(state, action, rng.get());
            return py::make_tuple(std::move(t.next), t.reward, t.terminal);
          },
          py::arg("state"), py::arg("action"), py::arg("rng"),
          "One transition: (next_state, reward, terminal), drawn with the aags.Rng `rng`.")
      .def_property_readonly("reward_bounds",
                             [](const Env& env) {
                               const RewardBounds b = env.reward_bounds();
                               return py::make_tuple(b.min, b.max);
                             },
                             "(R_min, R_max).")
      .def_property_readonly("time_limit", &Env::time_limit, "Steps of an episode.")
      .def_property_readonly("goal", [](const Env& env) { return cell_tuple(env.goal()); }, "Goal cell (x, y).")
      .def(
          "position", [](const Env& env, const State& state) { return cell_tuple(env.position(state)); },
          py::arg("state"), "Cell (x, y) of a state.")
      .def(
          "on_reef", [](const Env& env, const State& state) { return env.on_reef(state); }, py::arg("state"))
      .def_property_readonly("config", [](const Env& env) { return from_json(env.to_json()); },
                             "The resolved configuration (drawn start and goal included), as a dict.");
}

// An episode's metrics for one of the environment types.
class PyEpisodeTracker {
 public:
  PyEpisodeTracker(py::object env, py::handle start) : env_(std::move(env)) {
    if (py::isinstance<Sailing>(env_)) {
      const Sailing& sailing = env_.cast<const Sailing&>();
      tracker_.emplace<EpisodeTracker<Sailing>>(sailing, start.cast<const SailingState&>());
    } else if (py::isinstance<GridWorld>(env_)) {
      const GridWorld& grid = env_.cast<const GridWorld&>();
      tracker_.emplace<EpisodeTracker<GridWorld>>(grid, start.cast<const GridState&>());
    } else if (py::isinstance<FiniteMdp>(env_)) {
      const FiniteMdp& mdp = env_.cast<const FiniteMdp&>();
      tracker_.emplace<EpisodeTracker<FiniteMdp>>(mdp, start.cast<FiniteState>());
    } else {
      throw py::type_error("EpisodeTracker: env must be aags.Sailing, aags.GridWorld, aags.GridTunnel or a textbook environment (aags.FiniteMdp)");
    }
  }

  void record(py::handle next, double reward, bool terminal) {
    std::visit(
        [&](auto& tracker) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(tracker)>, std::monostate>) {
            using State = typename std::decay_t<decltype(tracker)>::State;
            tracker.record(Transition<State>{next.cast<State>(), reward, terminal});
          }
        },
        tracker_);
  }

  py::object metrics() const {
    return std::visit(
        [](const auto& tracker) -> py::object {
          if constexpr (std::is_same_v<std::decay_t<decltype(tracker)>, std::monostate>) {
            return py::none();
          } else {
            return from_json(to_json(tracker.metrics()));
          }
        },
        tracker_);
  }

 private:
  py::object env_;  // keeps the environment alive
  std::variant<std::monostate, EpisodeTracker<Sailing>, EpisodeTracker<GridWorld>, EpisodeTracker<FiniteMdp>> tracker_;
};

template <int Tag>
void bind_textbook_class(py::module_& m, py::class_<FiniteMdp>& base, const char* python_name, const char* env_name,
                         const std::string& header) {
  (void)base;
  // pybind11 keeps the pointer: the text must outlive the module.
  const char* doc = (new std::string(header + "\n\n" + parameter_doc(env_name)))->c_str();
  py::class_<TextbookEnvironment<Tag>, FiniteMdp>(m, python_name, doc)
      .def(py::init([env_name](const py::kwargs& kwargs) {
        return TextbookEnvironment<Tag>(make<FiniteMdp>(env_name, kwargs));
      }))
      .def_property_readonly_static("name", [env_name](py::handle) { return env_name; });
}

void bind_textbook(py::module_& m) {
  py::class_<FiniteMdp> base(m, "FiniteMdp", R"doc(A textbook environment: an exact finite MDP (docs/ENVIRONMENTS.md, "Textbook environments").

States are ints 0..num_states-1; env.transitions(state, action) lists every outcome of a
step as (probability, next_state, reward, terminal), exactly the distribution env.step
samples. Built by its subclasses: aags.FrozenLake, aags.Gambler, aags.RiverSwim,
aags.SixArms, aags.CliffWalking, aags.WindyCorridor.)doc");
  bind_environment_members<FiniteMdp>(base);
  base.def(
          "transitions",
          [](const FiniteMdp& env, const FiniteState& state, Action action) {
            check_state(env, state);
            check_action(env, state, action);
            py::list out;
            for (const FiniteOutcome& o : env.outcomes(state.index, action)) {
              out.append(py::make_tuple(o.probability, o.next, o.reward, o.terminal));
            }
            return out;
          },
          py::arg("state"), py::arg("action"),
          "Every outcome of `action` in `state`: a list of (probability, next_state, reward, terminal); the "
          "probabilities sum to 1.")
      .def_property_readonly("num_states", &FiniteMdp::num_states, "States 0..num_states-1.")
      .def_property_readonly("state_count", &FiniteMdp::state_count,
                             "The states an episode from the start can be in: the start and every state a "
                             "non-terminal transition enters from there (AAGS's frame_value \"states\").")
      .def_property_readonly("action_names", &FiniteMdp::action_names, "A name per action index (\"left\", ...).");
  bind_textbook_class<0>(m, base, "FrozenLake", "frozenlake",
                         "Gymnasium's FrozenLake-v1. Actions: 0 left, 1 down, 2 right, 3 up; state = row·ncol + col; "
                         "reward 1 on entering G; H and G terminal.");
  bind_textbook_class<1>(m, base, "Gambler", "gambler",
                         "Sutton & Barto's gambler (Example 4.3). State = capital 0..goal; action a stakes a + 1, "
                         "1..min(s, goal - s); reward 1 on reaching the goal; 0 and the goal terminal.");
  bind_textbook_class<2>(m, base, "RiverSwim", "riverswim",
                         "RiverSwim (Strehl & Littman 2008). Actions: 0 left (with the current), 1 right; start state 1; "
                         "rewards 5 and 10000 scaled by 1/10000.");
  bind_textbook_class<3>(m, base, "SixArms", "sixarms",
                         "SixArms (Strehl & Littman 2008). State 0 is the centre, 1..6 the rooms; start 0; rewards "
                         "50..6000 scaled by 1/6000.");
  bind_textbook_class<4>(m, base, "CliffWalking", "cliff",
                         "Gymnasium's CliffWalking, 4 × 12. Actions: 0 up, 1 right, 2 down, 3 left; -1 per step, -100 "
                         "and back to the start on the cliff; the goal terminal; slip: a random direction.");
  bind_textbook_class<5>(m, base, "WindyCorridor", "corridor",
                         "The windy corridor of docs/PLANNERS.md. Actions: 0 left, 1 right (pushed back with "
                         "probability push); -1 per step, +10 onto the goal (terminal).");
}

}  // namespace

void bind_environments(py::module_& m) {
  py::class_<SailingState>(m, "SailingState", R"doc(A sailing state: pose (x, y, heading) and the wind field.

aags.SailingState(x, y, heading, wind) with wind the (H, W) array of directions 0..7 indexed
[y][x] (env.wind_field(state), or state.to_dict()["wind"]), so aags.SailingState(**record)
rebuilds a state from its to_dict() record, e.g. one of a run_episode trace.)doc")
      .def(py::init(&make_sailing_state), py::arg("x"), py::arg("y"), py::arg("heading"), py::arg("wind"))
      .def(
          "to_dict",
          [](const SailingState& s, const Sailing& env) {
            py::dict d;
            d["x"] = s.x();
            d["y"] = s.y();
            d["heading"] = s.heading();
            d["wind"] = wind_rows(s, env.config().width, env.config().height);
            return d;
          },
          py::arg("env"), "{x, y, heading, wind}: plain values (JSON-ready); aags.SailingState(**d) is this state.")
      .def_property_readonly("x", &SailingState::x)
      .def_property_readonly("y", &SailingState::y)
      .def_property_readonly("heading", &SailingState::heading)
      .def_property_readonly("pose", [](const SailingState& s) { return py::make_tuple(s.x(), s.y(), s.heading()); })
      .def("wind", &SailingState::wind, py::arg("cell"), "Wind direction 0..7 of cell index y·W + x.")
      .def("__eq__", [](const SailingState& a, const SailingState& b) { return a == b; })
      .def("__hash__", [](const SailingState& s) { return static_cast<py::ssize_t>(s.hash()); })
      .def("__repr__", [](const SailingState& s) {
        return "SailingState(x=" + std::to_string(s.x()) + ", y=" + std::to_string(s.y()) +
               ", heading=" + std::to_string(s.heading()) + ")";
      });

  py::class_<GridState>(m, "GridState", "A grid-world state: the cell (x, y).")
      .def(py::init([](int x, int y) { return GridState{x, y}; }), py::arg("x"), py::arg("y"))
      .def_readonly("x", &GridState::x)
      .def_readonly("y", &GridState::y)
      .def("__eq__", [](const GridState& a, const GridState& b) { return a == b; })
      .def("__hash__", [](const GridState& s) { return static_cast<py::ssize_t>(std::hash<GridState>{}(s)); })
      .def("__iter__", [](const GridState& s) { return py::iter(py::make_tuple(s.x, s.y)); })
      .def("__repr__", [](const GridState& s) {
        return "GridState(x=" + std::to_string(s.x) + ", y=" + std::to_string(s.y) + ")";
      });

  // pybind11 keeps the pointers: the texts must outlive the module.
  static const std::string sailing_doc =
      "The sailing environment of the paper's main study (docs/ALGORITHMS.md §8).\n\naags.Sailing(**config): the keys of "
      "make_env(\"sailing\"); a bad key or value raises ValueError with the command line's message. Actions: 0, 1, "
      "2 (turn 0°, 45°, 90°, broken rudder).\n\n" + parameter_doc("sailing");
  py::class_<Sailing> sailing(m, "Sailing", sailing_doc.c_str());
  sailing.def(py::init([](const py::kwargs& kwargs) { return make<Sailing>("sailing", kwargs); }))
      .def_property_readonly_static("name", [](py::handle) { return "sailing"; })
      .def_property_readonly("width", [](const Sailing& s) { return s.config().width; })
      .def_property_readonly("height", [](const Sailing& s) { return s.config().height; })
      .def(
          "wind_field",
          [](const Sailing& env, const SailingState& state) {
            const int w = env.config().width;
            const int h = env.config().height;
            py::array_t<int> field({h, w});
            auto view = field.mutable_unchecked<2>();
            for (int y = 0; y < h; ++y) {
              for (int x = 0; x < w; ++x) view(y, x) = state.wind(env.cell_index({x, y}));
            }
            return field;
          },
          py::arg("state"), "The wind directions as an (H, W) numpy array indexed [y, x].");
  bind_environment_members<Sailing>(sailing);

  static const std::string grid_doc =
      "The grid world (docs/ALGORITHMS.md §8; paper Fig. 1).\n\naags.GridWorld(**config): the keys of make_env(\"grid_world\"). "
      "Actions: 0 S, 1 W, 2 N, 3 E, 4 stay; with probability slip_prob the agent stays. The goal is terminal.\n\n" +
      parameter_doc("grid_world");
  py::class_<GridWorld> grid(m, "GridWorld", grid_doc.c_str());
  grid.def(py::init([](const py::kwargs& kwargs) { return make<GridWorld>("grid_world", kwargs); }))
      .def_property_readonly_static("name", [](py::handle) { return "grid_world"; })
      .def_property_readonly("trap", [](const GridWorld& g) -> py::object {
        if (const auto trap = g.trap()) return cell_tuple(*trap);
        return py::none();
      });
  bind_environment_members<GridWorld>(grid);

  static const std::string tunnel_doc =
      "The tunnel of paper Fig. 1: a 35×11 grid world with a trap; the keys of aags.GridWorld, other defaults.\n\n" +
      parameter_doc("grid_tunnel");
  py::class_<GridTunnel, GridWorld>(m, "GridTunnel", tunnel_doc.c_str())
      .def(py::init([](const py::kwargs& kwargs) {
        return GridTunnel(make<GridWorld>("grid_tunnel", kwargs));
      }))
      .def_property_readonly_static("name", [](py::handle) { return "grid_tunnel"; });

  bind_textbook(m);

  py::class_<PyEpisodeTracker>(m, "EpisodeTracker", R"doc(Accumulates the episode metrics of docs/ALGORITHMS.md §8.

tracker = aags.EpisodeTracker(env, start); tracker.record(next_state, reward, terminal) for
every step; tracker.metrics is a dict: total_reward, steps, reef_steps, initial_distance,
final_distance, min_distance, first_step_at_goal (None when never), terminal.)doc")
      .def(py::init<py::object, py::handle>(), py::arg("env"), py::arg("start"))
      .def("record", &PyEpisodeTracker::record, py::arg("next_state"), py::arg("reward"), py::arg("terminal") = false)
      .def_property_readonly("metrics", &PyEpisodeTracker::metrics);
}

}  // namespace aags::python
