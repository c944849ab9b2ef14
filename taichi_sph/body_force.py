"""Body force per unit mass (gravity): a compile-time constant, so a scene without it compiles no term."""
import taichi as ti


@ti.data_oriented
class BodyForce:
    def __init__(self, g):
        self.g = ti.Vector(list(map(float, g)))

    @ti.func
    def value(self):
        return self.g
