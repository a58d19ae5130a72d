"""Rotation matrices from ZYZ Euler angles (radians), as pcl::superquadric::rotationFromEulerZYZ: Rz(phi) Ry(theta)
Rz(psi). Standard library only; shared by the report scripts."""
import math


def rot_zyz(phi, theta, psi):
    def rz(a):
        c, s = math.cos(a), math.sin(a)
        return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]

    def ry(a):
        c, s = math.cos(a), math.sin(a)
        return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]

    def mul(x, y):
        return [[sum(x[i][k] * y[k][j] for k in range(3)) for j in range(3)] for i in range(3)]

    return mul(mul(rz(phi), ry(theta)), rz(psi))
