"""Hand guiding in MuJoCo (Sec. 4.3 in simulation), scripted from Python, run in C++: the WMM holds the
paper's initial pose while a simulated operator pushes the tool about 20 mm along +x and lets go. The
controller sees only the wrench estimated from the joint torques (default model errors, noise, bias and
delay). Two trials per gain law with the operator varying; prints the peak and RMS operator force per law
(Table 4 on the real robot: 35.3 / 15.4 / 11.9 N peak) and exits non-zero unless variable < fixed."""

import sys
import time

import numpy as np

import vamm.sim

TRIALS = 2
DURATION = 8.0


def trial(law, seed):
    sim = vamm.sim.load("hand_guiding", seed=seed)
    hand = vamm.sim.sample_operator(vamm.sim.OperatorParameters(), vamm.sim.OperatorVariation(), seed)
    sim.attach_operator(hand)
    log = vamm.sim.run_trial(sim, law, **vamm.sim.hold_reference(sim, DURATION))
    if log["status"] != vamm.Status.OK or log["diverged"]:
        raise RuntimeError(f"{law} trial {seed}: {log['message']}")
    force = np.linalg.norm(log["true_wrench"][:, :3], axis=1)
    return force.max(), np.sqrt(np.mean(force**2)), log["tool_pose"][:, 0].max() - log["tool_pose"][0, 0]


def main():
    start = time.process_time()
    peaks = {}
    print(f"hand guiding in MuJoCo, {TRIALS} trials per law, wrench estimated from joint torques")
    print(f"{'law':10s} {'peak force/N':>14s} {'RMS force/N':>13s} {'compliance/mm':>15s}")
    for law in ("fixed", "tank", "variable"):
        results = np.array([trial(law, seed) for seed in range(1, TRIALS + 1)])
        peak, rms, compliance = results.mean(axis=0)
        peaks[law] = peak
        print(f"{law:10s} {peak:14.2f} {rms:13.2f} {1000 * compliance:15.1f}")
    simulated = 3 * TRIALS * DURATION
    print(f"{simulated:.0f} s simulated: real-time factor {simulated / (time.process_time() - start):.1f} per CPU second")
    return 0 if peaks["variable"] < peaks["fixed"] else 1


if __name__ == "__main__":
    sys.exit(main())
