#!/usr/bin/env python3
"""A plain PBVS controller in numpy, in reemvs's closed loop: the hand task of
the paper (eq. 5-7) without joint-limit avoidance and without the gaze task,
the same law as tests/consumer/plain_pbvs.hpp (C++).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plain_pbvs.py [SECONDS]
"""
import sys

import numpy as np
import reemvs


class PlainPbvs(reemvs.Controller):
    def step(self, inp):
        p, kin = self.params, self.kinematics
        qdot = np.zeros(len(inp.q))
        kin.update(inp.q)  # the robot's belief at its encoder readings
        if inp.hand.status == "lost" or inp.object.status == "lost":
            return reemvs.ControlOutput(qdot)
        mstarMm = reemvs.relative_to_goal(p.goal, inp.object.pose, inp.hand.pose)
        e, _ = reemvs.pbvs_error(mstarMm)                       # eq. 6
        J = kin.hand_task_jacobian(mstarMm, p.hand_joints)      # eq. 7
        qh = -p.hand_lambda * np.linalg.lstsq(J, e, rcond=None)[0]  # minimum-norm J^+ e
        peak = np.abs(qh).max()
        if peak > p.hand_max_velocity:
            qh *= p.hand_max_velocity / peak
        qdot[p.hand_joints] = qh
        return reemvs.ControlOutput(qdot, hand_active=True, e=e,
                                    columns={"plain_peak_qdot": min(peak, p.hand_max_velocity)})

    def columns(self):
        return ["plain_peak_qdot"]


if __name__ == "__main__":
    # Without the gaze task the head does not follow the hand: over longer runs
    # the hand leaves the image and the run ends lost (the built-in controller
    # has the gaze task, eq. 8-11).
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 6.0
    scenario = reemvs.load_scenario(reemvs.data_path("scenarios/pregrasp.yaml"), perception="ideal", duration=seconds)
    r = reemvs.run(scenario, controller=PlainPbvs())
    err = r.trace["true_err_t"]
    print(f"plain PBVS from Python: {r.status}, true hand error {1e3 * err[0]:.1f} mm -> {1e3 * err[-1]:.1f} mm "
          f"over {r.trace['time'][-1]:.1f} s")
    sys.exit(0 if err[-1] < 0.5 * err[0] else 1)
