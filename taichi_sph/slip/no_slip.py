import taichi as ti

MEANING = "v~_w = 2 v_w - v_f~: the velocity mirrored about the wall's, v = v_w on the surface"
NORMALS = False
CONTINUED = False


def sees(term) -> bool:
    return True


@ti.func
def dummy(v_wall, v_fluid, n, v_continued):
    return 2.0 * v_wall - v_fluid
