"""hd.plot_platform: the drawn lines are the scene's, the axes have equal spans, the text
stays inside the figure, both leg types draw."""

from __future__ import annotations

import numpy as np
import pytest
from mpl_toolkits.mplot3d import proj3d
from mpl_toolkits.mplot3d.art3d import Text3D

import hexadyn as hd
from hexadyn.plotting.scene import platform_scene


def _text_inside(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    W, H = fig.bbox.width, fig.bbox.height
    r = canvas.get_renderer()
    undrawn = set()  # tick labels of ticks outside the axis range are kept but not drawn
    for ax in fig.axes:
        for axis in [ax.xaxis, ax.yaxis] + ([ax.zaxis] if hasattr(ax, "zaxis") else []):
            lo, hi = sorted(axis.get_view_interval())
            for tick in axis.get_major_ticks():
                if not lo - 1e-9 <= tick.get_loc() <= hi + 1e-9:
                    undrawn.add(id(tick.label1))
    for t in fig.findobj(lambda a: hasattr(a, "get_text") and a.get_visible()):
        if not t.get_text().strip() or id(t) in undrawn:
            continue
        if isinstance(t, Text3D):  # its 2-D position exists only while drawn: project it
            ax = t.axes
            x, y, _ = proj3d.proj_transform(*t.get_position_3d(), ax.get_proj())
            px, py = ax.transData.transform((x, y))
            assert 0 <= px <= W and 0 <= py <= H, t.get_text()
            continue
        bb = t.get_window_extent(r)
        assert bb.x0 >= -1 and bb.y0 >= -1 and bb.x1 <= W + 1 and bb.y1 <= H + 1, t.get_text()


@pytest.mark.parametrize("name", ["yildiz2012", "liu2012", "yildiz2012_twobody"])
def test_view_draws_the_scene_at_equal_aspect(name):
    plat = hd.preset(name)
    pose = plat.home
    art = hd.plot_platform(plat, pose)
    sc = platform_scene(plat, pose)
    for i in range(6):
        x, y, z = art.cylinders[i].get_data_3d()
        np.testing.assert_allclose(np.c_[x, y, z], sc.cylinder[0, i])
        x, y, z = art.pistons[i].get_data_3d()
        np.testing.assert_allclose(np.c_[x, y, z], sc.piston[0, i])
    ax = art.axes
    spans = [np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())]
    np.testing.assert_allclose(spans, spans[0], rtol=1e-9)
    np.testing.assert_allclose(ax.get_box_aspect(), ax.get_box_aspect()[0], rtol=1e-9)
    assert len(art.labels) == 6 and (art.base is None) == (plat.legs.kind == "pss")
    assert plat.name in ax.get_title()
    _text_inside(ax.figure)


def test_update_moves_the_artists_to_another_pose():
    plat = hd.preset("yildiz2012")
    poses = hd.Pose.from_angles([[0, 0, 0.4], [0.01, 0, 0.43]], [[0, 0, 0], [0.05, 0, 0]])
    sc = platform_scene(plat, poses)
    art = hd.plot_platform(plat, poses[0])
    art.update(sc, 1, leg_colours=["red"] * 6)
    x, y, z = art.platform_joints.get_data_3d()
    np.testing.assert_allclose(np.c_[x, y, z], sc.platform_joints[1])
    assert art.cylinders[0].get_color() == "red"


def test_batch_pose_is_refused():
    plat = hd.preset("yildiz2012")
    with pytest.raises(ValueError, match="one pose"):
        hd.plot_platform(plat, hd.Pose.from_angles([[0, 0, 0.4]] * 2, [[0, 0, 0]] * 2))
