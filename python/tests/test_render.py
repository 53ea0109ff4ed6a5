"""pcofm.render: offscreen shaded pictures of a mesh coloured by its symmetry."""
import numpy as np
import pytest

import pcofm
import pcofm.render

matplotlib = pytest.importorskip("matplotlib")
import matplotlib.image  # noqa: E402


def test_a_mirror_built_animal_seen_along_its_mirror_normal_is_symmetric(tmp_path):
    s = pcofm.make_shape("animal", target_vertices=1500)  # mirror-built in x, unbent
    out = tmp_path / "front.png"
    # view (0, 0): the camera looks down -z, with x to the right of the image.
    pcofm.render.render(s["V"], s["F"], T=s["symmetry"], out=str(out), view=(0.0, 0.0),
                        size=(320, 240))
    img = matplotlib.image.imread(str(out))[:, :, :3]
    assert img.shape == (240, 320, 3)
    mask = np.any(img < 0.98, axis=2)  # not the white background
    assert 0.05 < mask.mean() < 0.9
    # The silhouette is its own mirror image (x -> -x is the image's left-right flip) ...
    flipped = mask[:, ::-1]
    iou = (mask & flipped).sum() / (mask | flipped).sum()
    assert iou > 0.9, iou
    # ... and the colours say which half is which: same hue, different lightness.
    lightness = img.mean(axis=2)
    left = lightness[:, :160][mask[:, :160]].mean()
    right = lightness[:, 160:][mask[:, 160:]].mean()
    assert abs(left - right) > 0.03, (left, right)


def test_command_line_and_its_errors(tmp_path, capsys):
    s = pcofm.make_shape("sphere", target_vertices=1000)
    mesh = tmp_path / "s.off"
    pcofm.save_mesh(str(mesh), s["V"], s["F"])
    good = tmp_path / "t.map"
    np.savetxt(good, s["symmetry"], fmt="%d")
    assert pcofm.render.main([str(mesh), "--map", str(good), "--out", str(tmp_path / "a.png"),
                              "--size", "64,48"]) == 0
    assert matplotlib.image.imread(str(tmp_path / "a.png")).shape[:2] == (48, 64)
    bad = tmp_path / "bad.map"
    bad.write_text("0\n1\n")
    assert pcofm.render.main([str(mesh), "--map", str(bad), "--out", str(tmp_path / "b.png")]) == 1
    assert "bad.map: expected" in capsys.readouterr().err
    assert not (tmp_path / "b.png").exists()
    with pytest.raises(pcofm.Error, match="colors"):
        pcofm.render.render(s["V"], s["F"], colors=np.zeros((3, 3)))
