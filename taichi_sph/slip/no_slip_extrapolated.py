import taichi as ti

MEANING = (
    "v~_w = v_c: the fluid's velocity continued into the wall to the wall particle, from a least-squares fit "
    "v = v_w + a y + b y^2 to the fluid above the nearest surface point (y: the height above it); v = v_w on the "
    "surface, and a linear or parabolic profile is continued exactly"
)
NORMALS = True
CONTINUED = True


def sees(term) -> bool:
    return True


@ti.func
def dummy(v_wall, v_fluid, n, v_continued):
    return v_continued
