"""Simulate the vehicle open-loop under a fixed thrust schedule and plot the result.

``python -m auv_env.demo [--coefficients hong2022] [--out demo_output] [--duration 120]``
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import coefficients
from auv_env.ops import FLOAT_OPS
from auv_env.physics.dynamics import STATE_DIM, integrate
from auv_env.physics.thrusters import ThrusterLayout, ThrusterModel


def thrust_schedule(t: float) -> tuple[float, float, float]:
    """Normalised thruster commands (port, starboard, vertical_port, vertical_starboard) at time t."""
    if t < 30.0:  # accelerate straight ahead and dive
        return (0.8, 0.8, 0.15, 0.15)
    if t < 60.0:  # turn to starboard (port thruster harder), hold depth roughly
        return (0.8, 0.4, 0.05, 0.05)
    if t < 90.0:  # full ahead, rise on the 3 N buoyancy
        return (1.0, 1.0, 0.0, 0.0)
    return (0.0, 0.0, 0.0, 0.0)  # coast


def simulate(coeffs: coefficients.CoefficientSet, duration: float = 120.0, dt: float = 0.05) -> dict[str, np.ndarray]:
    """Open-loop rollout through the env's thruster model (with lag). Returns time, state and tau arrays.

    ``tau`` is the mean generalised force over each step - the one acting on the vehicle, as in the environments.
    """
    model = ThrusterModel(ThrusterLayout.default(), action_mode="thrusters", dt=dt, lag=True)
    steps = round(duration / dt)
    states = np.empty((steps + 1, STATE_DIM))
    taus = np.empty((steps, 3))
    state = (0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    forces = [0.0] * model.count
    states[0] = state
    for k in range(steps):
        commanded, _ = model.commanded_forces(FLOAT_OPS, thrust_schedule(k * dt))
        delivered, forces = model.respond(FLOAT_OPS, forces, commanded)
        tau = model.wrench(FLOAT_OPS, delivered)
        taus[k] = tau
        state = integrate(state, tau, coeffs, dt)
        states[k + 1] = state
    return {"time": np.arange(steps + 1) * dt, "state": states, "tau": taus}


def plot(result: dict[str, np.ndarray], coeffs: coefficients.CoefficientSet, path: Path) -> None:
    """Write a 4-panel figure: track, depth, body velocities and forces."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t, s, tau = result["time"], result["state"], result["tau"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    ax[0, 0].plot(s[:, 1], s[:, 0])
    ax[0, 0].set(xlabel="east y (m)", ylabel="north x (m)", title="track (top view)", aspect="equal")
    ax[0, 1].plot(t, s[:, 2])
    ax[0, 1].invert_yaxis()
    ax[0, 1].set(xlabel="time (s)", ylabel="depth z (m)", title="depth")
    for i, label in ((4, "u (m/s)"), (5, "v (m/s)"), (6, "w (m/s)"), (7, "r (rad/s)")):
        ax[1, 0].plot(t, s[:, i], label=label)
    ax[1, 0].legend()
    ax[1, 0].set(xlabel="time (s)", title="body velocities")
    for i, label in enumerate(("tau_X (N)", "tau_Z (N)", "tau_N (N m)")):
        ax[1, 1].plot(t[:-1], tau[:, i], label=label)
    ax[1, 1].legend()
    ax[1, 1].set(xlabel="time (s)", title="generalised forces")
    fig.suptitle(f"Open-loop thrust schedule, coefficient set '{coeffs.name}'")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--coefficients", default="hong2022", help="set name or TOML path (default: hong2022)")
    parser.add_argument("--out", default="demo_output", help="output folder (default: demo_output)")
    parser.add_argument("--duration", type=float, default=120.0, help="simulated seconds (default: 120)")
    args = parser.parse_args(argv)
    coeffs = coefficients.load(args.coefficients)
    result = simulate(coeffs, args.duration)
    out = Path(args.out) / f"demo_{coeffs.name}.png"
    plot(result, coeffs, out)
    s = result["state"]
    print(f"set {coeffs.name}: max surge speed {s[:, 4].max():.3f} m/s, final depth {s[-1, 2]:.2f} m, "
          f"distance {np.hypot(*(s[-1, :2] - s[0, :2])):.1f} m; plot written to {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
