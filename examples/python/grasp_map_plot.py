"""Build a small grasp map and plot its per-face grasp frequency with matplotlib.

    python3 grasp_map_plot.py [OUT.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import graspmap

out = sys.argv[1] if len(sys.argv) > 1 else "banana_map.png"
banana = graspmap.builtin_object("banana")
grasp_map = graspmap.GraspMap.build(banana, grasps=10, seed=1)
grasp_map.save("banana_map.h5")
frequency = grasp_map.frequency
print(f"{grasp_map.grasps} grasps cover {grasp_map.coverage:.1%} of the faces")

figure = plt.figure(figsize=(6, 5))
axes = figure.add_subplot(projection="3d")
colours = plt.cm.viridis(frequency / max(frequency.max(), 1))
axes.add_collection3d(Poly3DCollection(banana.vertices[banana.faces], facecolors=colours))
low, high = banana.bounds
axes.set(xlim=(low[0], high[0]), ylim=(low[1], high[1]), zlim=(low[2], high[2]))
axes.set_title("grasp frequency per face")
figure.savefig(out, dpi=80)
print(f"wrote {out}")
