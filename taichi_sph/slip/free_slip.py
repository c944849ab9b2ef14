import taichi as ti

MEANING = "v~_w = v_f~ + 2 ((v_w - v_f~) . n) n: the normal velocity mirrored only, an impermeable wall without shear"
NORMALS = True
CONTINUED = False


def sees(term) -> bool:
    return term.at_free_slip_walls  # a term (or its class) that states it keeps its wall force at free-slip walls


@ti.func
def dummy(v_wall, v_fluid, n, v_continued):
    return v_fluid + 2.0 * (v_wall - v_fluid).dot(n) * n
