"""A batch of MuJoCo simulations of one model, stepped together with ``mujoco.rollout``.

The whole batch lives in one preallocated ``(batch, nstate)`` array of MuJoCo's full physics
state; ``qpos`` and ``qvel`` are views into it (and ``torch`` views of those), so observations are
read without copies. Each policy step runs ``substeps`` physics steps for every simulation in C,
on a thread pool. Each simulation starts every step from a zero solver warm-start, so a
simulation's trajectory does not depend on which others share its batch.

Equality constraints (the welds that grasp objects, :mod:`unn_rl.envs.grasp`) are switched per
simulation: which are active is passed to ``mujoco.rollout`` with the controls (MuJoCo's
``mjSTATE_EQ_ACTIVE`` is not part of the physics state, so a thread's MjData would otherwise carry
one simulation's switches into the next), and a simulation whose equality data is changed (a
weld's relative pose, set when it switches on) gets its own copy of the model, as does one whose
bodies' masses are changed (mass randomisation).
"""
from __future__ import annotations

import copy

import mujoco
import numpy as np
import torch
from mujoco import rollout

_FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


def _state_slice(model: mujoco.MjModel, element: mujoco.mjtState) -> slice:
    """Where one state element (e.g. qpos) sits inside the full physics state vector."""
    start = 0
    for bit in range(int(mujoco.mjtState.mjNSTATE)):
        flag = 1 << bit
        if not int(_FULL) & flag:
            continue
        size = mujoco.mj_stateSize(model, flag)
        if flag == int(element):
            return slice(start, start + size)
        start += size
    raise ValueError(f"{element} is not part of the full physics state")


class BatchedPhysics:
    """Named access to a batch of simulations of one compiled model.

    Args:
        model: the compiled model.
        batch_size: number of simulations.
        substeps: physics steps per :meth:`step`.
        nthread: threads stepping the batch (0 steps on the calling thread).
    """

    def __init__(self, model: mujoco.MjModel, batch_size: int, substeps: int = 4, nthread: int = 2):
        self.model, self.batch_size, self.substeps = model, batch_size, substeps
        self.nthread = max(0, min(nthread, batch_size))
        self._datas = [mujoco.MjData(model) for _ in range(max(1, self.nthread))]
        self._rollout = rollout.Rollout(nthread=self.nthread)
        self.nstate = mujoco.mj_stateSize(model, _FULL)
        self._qpos_slice = _state_slice(model, mujoco.mjtState.mjSTATE_QPOS)
        self._qvel_slice = _state_slice(model, mujoco.mjtState.mjSTATE_QVEL)
        act = _state_slice(model, mujoco.mjtState.mjSTATE_ACT)
        # Integrated-velocity servos hold their target in the activation: a reset puts it at the
        # joint's new position, or the servo would pull the joint back to the home target.
        servos = np.flatnonzero((model.actuator_dyntype == mujoco.mjtDyn.mjDYN_INTEGRATOR)
                                & (model.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT))
        self._target_columns = act.start + model.actuator_actadr[servos]
        self._target_qpos = model.jnt_qposadr[model.actuator_trnid[servos, 0]]
        home = mujoco.MjData(model)
        self._home_state = np.empty(self.nstate)
        mujoco.mj_getState(model, home, self._home_state, _FULL)
        self.state = np.tile(self._home_state, (batch_size, 1))
        self._trajectory = np.empty((batch_size, substeps, self.nstate))
        self.sensordata = np.zeros((batch_size, substeps, model.nsensordata))
        self._control_spec = mujoco.mjtState.mjSTATE_CTRL | (mujoco.mjtState.mjSTATE_EQ_ACTIVE if model.neq else 0)
        self._control = np.zeros((batch_size, substeps, model.nu + model.neq))
        self.eq_active = np.tile(model.eq_active0.astype(np.float64), (batch_size, 1))
        self._warmstart = np.zeros((batch_size, model.nv))
        self._models = [model] * batch_size
        self._scratch = mujoco.MjData(model)
        self.version = 0  # bumped whenever the state changes, so derived quantities can be cached
        self._per_state: dict = {}
        self._per_state_version = self.version

    @property
    def qpos(self) -> np.ndarray:
        """Joint positions of every simulation, (batch, nq); a writable view."""
        return self.state[:, self._qpos_slice]

    @property
    def qvel(self) -> np.ndarray:
        """Joint velocities of every simulation, (batch, nv); a writable view."""
        return self.state[:, self._qvel_slice]

    def per_state(self, key, compute):
        """A quantity derived from the state, computed once per state: ``compute()`` on the first call
        after each step or reset, the stored value on later calls with the same key.

        A step's observation, reward, metrics and termination test all read the same state, and
        several need the same derived quantities (an effector's pose, a body's rotation).

        Args:
            key: a hashable naming the quantity (an object of the caller's, or a tuple with one).
            compute: a function of no arguments that computes it; its result must not be changed
                in place by the callers.

        Returns:
            The quantity.
        """
        if self._per_state_version != self.version:
            self._per_state.clear()
            self._per_state_version = self.version
        if key not in self._per_state:
            self._per_state[key] = compute()
        return self._per_state[key]

    def qpos_torch(self) -> torch.Tensor:
        """``qpos`` as a torch tensor sharing memory with the state."""
        return torch.from_numpy(self.qpos)

    def qvel_torch(self) -> torch.Tensor:
        """``qvel`` as a torch tensor sharing memory with the state."""
        return torch.from_numpy(self.qvel)

    def reset(self, ids: np.ndarray, qpos: np.ndarray | None = None, qvel: np.ndarray | None = None) -> None:
        """Puts simulations ``ids`` back to the model's home state, then sets their qpos / qvel.

        Args:
            ids: indices of the simulations to reset.
            qpos: their new joint positions, (len(ids), nq); home when None.
            qvel: their new joint velocities, (len(ids), nv); zero when None.
        """
        self.version += 1
        self.state[ids] = self._home_state
        self.eq_active[ids] = self.model.eq_active0
        if qpos is not None:
            self.state[ids, self._qpos_slice] = qpos
            if len(self._target_columns):
                self.state[np.ix_(ids, self._target_columns)] = np.asarray(qpos)[:, self._target_qpos]
        if qvel is not None:
            self.state[ids, self._qvel_slice] = qvel

    def step(self, ctrl: np.ndarray) -> np.ndarray:
        """Advances every simulation by ``substeps`` physics steps under constant controls.

        Args:
            ctrl: actuator controls, (batch, nu).

        Returns:
            Sensor readings of every substep, (batch, substeps, nsensordata).
        """
        self._control[:, :, : self.model.nu] = ctrl[:, None, :]
        self._control[:, :, self.model.nu :] = self.eq_active[:, None, :]
        self._rollout.rollout(
            self._models, self._datas, self.state, self._control, control_spec=self._control_spec, nstep=self.substeps,
            initial_warmstart=self._warmstart, state=self._trajectory, sensordata=self.sensordata,
            skip_checks=True,
        )
        self.state[:] = self._trajectory[:, -1]
        self.version += 1
        return self.sensordata

    def body_poses(self, ids: np.ndarray, bodies: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """World poses of some bodies in some simulations (from their kinematics, on this thread).

        Args:
            ids: simulation indices.
            bodies: body ids.

        Returns:
            Positions (len(ids), len(bodies), 3) and quaternions (len(ids), len(bodies), 4, w first).
        """
        pos, quat = np.empty((len(ids), len(bodies), 3)), np.empty((len(ids), len(bodies), 4))
        for row, index in enumerate(ids):
            mujoco.mj_setState(self.model, self._scratch, self.state[index], _FULL)
            mujoco.mj_kinematics(self.model, self._scratch)
            pos[row], quat[row] = self._scratch.xpos[bodies], self._scratch.xquat[bodies]
        return pos, quat

    def set_equality(self, index: int, equality: int, active: bool, data: np.ndarray | None = None) -> None:
        """Switches one equality constraint of one simulation, optionally with new constraint data.

        Args:
            index: the simulation.
            equality: the equality's id.
            active: whether it acts from the next step on.
            data: its new ``eq_data`` row (e.g. a weld's anchor and relative pose); kept when None.
        """
        if data is not None:
            self._own_model(index).eq_data[equality] = data
        self.eq_active[index, equality] = float(active)

    def scale_body_masses(self, index: int, bodies: np.ndarray, scale: np.ndarray) -> None:
        """Sets some bodies' masses and rotational inertias in one simulation to the model's times a factor.

        Args:
            index: the simulation.
            bodies: body ids.
            scale: each body's factor, (len(bodies),).
        """
        model = self._own_model(index)
        model.body_mass[bodies] = self.model.body_mass[bodies] * scale
        model.body_inertia[bodies] = self.model.body_inertia[bodies] * scale[:, None]

    def _own_model(self, index: int) -> mujoco.MjModel:
        """Simulation ``index``'s own copy of the model, made on first use, for per-simulation parameters."""
        if self._models[index] is self.model:
            self._models[index] = copy.copy(self.model)  # MjModel's copy is a deep one
        return self._models[index]

    def diverged(self) -> np.ndarray:
        """Boolean mask of simulations whose state holds NaN or infinite values."""
        return ~np.isfinite(self.state).all(axis=1)

    def data_for(self, index: int) -> mujoco.MjData:
        """A fresh MjData holding simulation ``index``'s state, forward-computed (for rendering)."""
        model = self._models[index]
        data = mujoco.MjData(model)
        mujoco.mj_setState(model, data, self.state[index], _FULL)
        data.eq_active[:] = self.eq_active[index]
        mujoco.mj_forward(model, data)
        return data

    def close(self) -> None:
        """Stops the thread pool."""
        self._rollout.close()
