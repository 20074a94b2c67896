#!/usr/bin/env python3
"""A marker detector of one's own in Python, on OpenCV's own ArUco
(python3-opencv), in place of reemvs's: the built-in controller servoes the
hand on what it finds in the head camera's images.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/opencv_detector.py [SECONDS]
"""
import sys

import cv2
import numpy as np
import reemvs


class OpenCvAruco(reemvs.Detector):
    def setup(self, params):
        k = params.K
        self.K = np.array([[k.fx, 0, k.cx], [0, k.fy, k.cy], [0, 0, 1]])
        self.hand, self.object = params.hand, params.object
        self.dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_ARUCO_ORIGINAL)
        self.aruco = cv2.aruco.DetectorParameters_create()
        self.aruco.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        self.aruco.cornerRefinementWinSize = 2  # reemvs's choice: 5 px reaches past the quiet zone

    def pose(self, corners, side):
        """cMx of a square marker of `side` (m) from its 4 corners, and the RMS reprojection error (px)."""
        h = side / 2
        obj = np.array([[-h, h, 0], [h, h, 0], [h, -h, 0], [-h, -h, 0]], dtype=np.float64)
        ok, rvec, tvec = cv2.solvePnP(obj, corners, self.K, None, flags=cv2.SOLVEPNP_IPPE_SQUARE)
        if not ok or not np.all(np.isfinite(tvec)):
            return None, np.inf
        back, _ = cv2.projectPoints(obj, rvec, tvec, self.K, None)
        M = np.eye(4)
        M[:3, :3], M[:3, 3] = cv2.Rodrigues(rvec)[0], tvec.ravel()
        return M, float(np.sqrt(np.mean(np.sum((back.reshape(4, 2) - corners) ** 2, axis=1))))

    def detect(self, image, stamp):
        gray = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        found, ids, _ = cv2.aruco.detectMarkers(gray, self.dictionary, parameters=self.aruco)
        seen = {int(i): c.reshape(4, 2).astype(np.float64) for i, c in zip(ids.ravel(), found)} if ids is not None else {}
        out = {"hand": None, "object": None}
        if self.object.id in seen:
            pose, _ = self.pose(seen[self.object.id], self.object.side)
            if pose is not None:
                out["object"] = {"pose": pose, "corners": seen[self.object.id]}
        best = None  # the hand: the member of its set that explains its corners best, as cMm
        for m in self.hand:
            if m.id in seen:
                pose, err = self.pose(seen[m.id], m.side)
                if pose is not None and (best is None or err < best[0]):
                    best = (err, pose @ np.linalg.inv(m.pose_in_hand_marker), seen[m.id])
        if best is not None:
            out["hand"] = {"pose": best[1], "corners": best[2], "reprojection_error": best[0]}
        return out


if __name__ == "__main__":
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 40.0
    scenario = reemvs.load_scenario(reemvs.data_path("scenarios/pregrasp.yaml"), perception="aruco", duration=seconds)
    r = reemvs.run(scenario, detector=OpenCvAruco())
    m = r.metrics
    print(f"OpenCV's ArUco from Python: {r.status} at {m['time_to_converge_s']} s, true error "
          f"{1e3 * m['final_true_error_t_m']:.2f} mm / {np.degrees(m['final_true_error_r_rad']):.2f} deg, "
          f"markers seen in {100 * m['markers_visible_fraction']:.0f} % of the images, detector {m['detector']}")
    sys.exit(0 if r.converged else 1)
