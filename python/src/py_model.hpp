#pragma once
// PyModel: a user's Python simulator as an aags::GenerativeModel (aags/model.hpp), the one
// adapter the planners (planners.cpp) and the study runner (study_models.cpp) use. The
// protocol (docs/PYTHON.md): actions(state) -> sequence of ints, step(state, action, rng) ->
// (next_state, reward, terminal), reward_bounds = (R_min, R_max), optionally value_bounds and state_count. PyState holds the Python
// object and its hash (computed once), equality is Python's ==; step() lends the
// planner's aags::Rng to the aags.Rng object passed to Python. Every call needs the GIL.

#include <array>
#include <climits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "aags/error.hpp"
#include "aags/model.hpp"
#include "bindings.hpp"
#include "py_state.hpp"

namespace aags::python {

class PyModel;

// The actions of a state, fetched from Python only when iterated (the search graph reads
// them only for a new state). Up to kInline actions are kept in the object itself: UCT's
// rollouts ask for the actions of every state they pass, and a heap block per call was
// most of the cost the binding added to it.
class PyActions {
 public:
  static constexpr std::size_t kInline = 16;

  PyActions(const PyModel& model, const PyState& state) noexcept : model_(&model), state_(&state) {}
  const Action* begin() const {
    fetch();
    return data();
  }
  const Action* end() const {
    fetch();
    return data() + size_;
  }

 private:
  friend class PyModel;
  const Action* data() const noexcept { return size_ <= kInline ? inline_.data() : heap_.data(); }
  void fetch() const;
  const PyModel* model_;
  const PyState* state_;
  mutable bool fetched_ = false;
  mutable std::size_t size_ = 0;
  mutable std::array<Action, kInline> inline_;
  mutable std::vector<Action> heap_;  // more than kInline actions
};

class PyModel {
 public:
  using State = PyState;

  explicit PyModel(py::object model) : model_(std::move(model)) {
    const std::string missing = missing_members(model_, {"actions", "step", "reward_bounds"});
    if (!missing.empty()) {
      throw py::type_error("model " + repr_of(model_) +
                           " is not a simulator: it needs actions(state), step(state, action, rng) and "
                           "reward_bounds = (R_min, R_max); missing: " + missing);
    }
    actions_ = model_.attr("actions");
    step_ = model_.attr("step");
    bounds_ = reward_bounds_of(model_);
    value_bounds_ = value_bounds_of(model_);
    state_count_ = state_count_of(model_);
    rng_object_ = py::cast(PyRng(0));
    rng_ = rng_object_.cast<PyRng*>();
  }

  PyActions actions(const State& state) const noexcept { return PyActions(*this, state); }

  // actions(state) from Python into `out` (its inline array, or its heap vector beyond kInline).
  void fetch_actions(const State& state, const PyActions& out) const {
    py::object result = py::reinterpret_steal<py::object>(PyObject_CallOneArg(actions_.ptr(), state.value.ptr()));
    if (!result) throw py::error_already_set();
    py::object sequence = py::reinterpret_steal<py::object>(
        PySequence_Fast(result.ptr(), "actions(state) must return a sequence of ints"));
    if (!sequence) throw py::error_already_set();
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(sequence.ptr());
    PyObject** items = PySequence_Fast_ITEMS(sequence.ptr());
    const auto count = static_cast<std::size_t>(n);
    if (count > PyActions::kInline) out.heap_.resize(count);
    Action* actions = count > PyActions::kInline ? out.heap_.data() : out.inline_.data();
    for (Py_ssize_t i = 0; i < n; ++i) {
      const long a = PyLong_AsLong(items[i]);
      if (a == -1 && PyErr_Occurred()) {
        PyErr_Clear();
        throw py::type_error("actions(" + repr_of(state.value) + ") must return a sequence of ints, got " + repr_of(result));
      }
      if (a < INT_MIN || a > INT_MAX) throw_invalid("action", a, "actions must fit in a C int");
      actions[static_cast<std::size_t>(i)] = static_cast<Action>(a);
    }
    out.size_ = count;
  }

  Transition<State> step(const State& state, Action action, Rng& rng) const {
    const PyRng::Loan loan(*rng_, rng);
    PyObject* action_object = PyLong_FromLong(action);
    if (action_object == nullptr) throw py::error_already_set();
    PyObject* args[3] = {state.value.ptr(), action_object, rng_object_.ptr()};
    PyObject* raw = PyObject_Vectorcall(step_.ptr(), args, 3, nullptr);
    Py_DECREF(action_object);
    if (raw == nullptr) throw py::error_already_set();
    const py::object result = py::reinterpret_steal<py::object>(raw);

    PyObject* next = nullptr;
    PyObject* reward = nullptr;
    PyObject* terminal = nullptr;
    if (PyTuple_Check(raw) && PyTuple_GET_SIZE(raw) == 3) {
      next = PyTuple_GET_ITEM(raw, 0);
      reward = PyTuple_GET_ITEM(raw, 1);
      terminal = PyTuple_GET_ITEM(raw, 2);
    } else if (PyList_Check(raw) && PyList_GET_SIZE(raw) == 3) {
      next = PyList_GET_ITEM(raw, 0);
      reward = PyList_GET_ITEM(raw, 1);
      terminal = PyList_GET_ITEM(raw, 2);
    } else {
      throw py::type_error("step(state, action, rng) must return (next_state, reward, terminal), got " + repr_of(result));
    }
    const double r = PyFloat_AsDouble(reward);
    if (r == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw py::type_error("step(state, action, rng) returned reward " + repr_of(reward) + ", expected a number");
    }
    // The bounds V_min, V_max of every planner assume R_min <= r <= R_max (Lemma 1).
    if (!(r >= bounds_.min && r <= bounds_.max)) {
      std::ostringstream allowed;
      allowed.precision(17);
      allowed << "must be within reward_bounds = (" << bounds_.min << ", " << bounds_.max << ")";
      throw_invalid("reward returned by step()", r, allowed.str());
    }
    const int is_terminal = PyObject_IsTrue(terminal);
    if (is_terminal < 0) throw py::error_already_set();
    return {PyState::from(next), r, is_terminal == 1};
  }

  RewardBounds reward_bounds() const noexcept { return bounds_; }
  std::optional<ValueBounds> value_bounds() const noexcept { return value_bounds_; }
  std::optional<std::size_t> state_count() const noexcept { return state_count_; }
  const py::object& object() const noexcept { return model_; }

 private:
  py::object model_;
  py::object actions_;
  py::object step_;
  py::object rng_object_;  // the aags.Rng handed to step
  PyRng* rng_ = nullptr;
  RewardBounds bounds_;
  std::optional<ValueBounds> value_bounds_;  // the model's own, if it declares one
  std::optional<std::size_t> state_count_;   // likewise
};

inline void PyActions::fetch() const {
  if (fetched_) return;
  model_->fetch_actions(*state_, *this);
  fetched_ = true;
}

static_assert(GenerativeModel<PyModel>);

}  // namespace aags::python
