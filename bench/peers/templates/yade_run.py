# Written by bench/peers/peers.py from bench/peers/templates/yade_run.py (run with yade -j T -n -x THIS).
# The shared 3D specimen and exactly its bond list: cohesion is set on every pair within a small gap on
# the first step, then every sphere pair not in the list is erased. SI units.
import math
import time

N, STEPS, WARMUP = @N@, @STEPS@, @WARMUP@
rock = O.materials.append(CohFrictMat(young=@YOUNG@, poisson=1.0, density=@DENSITY@, frictionAngle=math.atan(@MU@),
                                      normalCohesion=@COHESION@, shearCohesion=@COHESION@, momentRotationLaw=False,
                                      fragile=True, isCohesive=True, label="rock"))
steel = O.materials.append(CohFrictMat(young=@YOUNG@, poisson=1.0, density=7800.0, frictionAngle=0.0,
                                       normalCohesion=0.0, shearCohesion=0.0, momentRotationLaw=False,
                                       isCohesive=False, label="steel"))
spheres = []
with open("@CSV@") as f:
    next(f)
    for line in f:
        x, y, z, r = map(float, line.split(","))
        spheres.append(sphere((x, y, z), r, material=rock))
O.bodies.append(spheres)
lo, hi = @LO@, @HI@
t = 0.005
cx, cy = 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])
ex, ey = 0.75 * (hi[0] - lo[0]), 0.75 * (hi[1] - lo[1])
bottom = O.bodies.append(box((cx, cy, lo[2] - t), (ex, ey, t), fixed=True, material=steel))
top = O.bodies.append(box((cx, cy, hi[2] + t), (ex, ey, t), fixed=True, material=steel))
O.bodies[bottom].state.vel = (0, 0, @SPEED@)
O.bodies[top].state.vel = (0, 0, -@SPEED@)

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=@FACTOR@, label="bo1"), Bo1_Box_Aabb()], verletDist=@SKIN@),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=@FACTOR@, label="ig2"), Ig2_Box_Sphere_ScGeom6D()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, label="ip2")],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(label="law")]),
    NewtonIntegrator(damping=@DAMPING@, gravity=(0, 0, 0)),
]
O.dt = @DT@
O.step()
bo1.aabbEnlargeFactor = 1.0
ig2.interactionDetectionFactor = 1.0
ip2.setCohesionNow = False
ip2.setCohesionOnNewContacts = False
wanted = set()
with open("@BONDS@") as f:
    for line in f:
        i, j = map(int, line.split())
        wanted.add((i, j))
extra = [(I.id1, I.id2) for I in O.interactions if max(I.id1, I.id2) < N and (min(I.id1, I.id2), max(I.id1, I.id2)) not in wanted]
for a, b in extra:
    O.interactions.erase(a, b)


def bonds():
    return sum(1 for I in O.interactions
               if I.isReal and max(I.id1, I.id2) < N and I.phys.cohesionBroken is False)


bonds_start = bonds()
O.run(WARMUP - 1, True)
t0 = time.time()
O.run(STEPS, True)
seconds = time.time() - t0
print("YADE_TIMED steps=%d seconds=%.6f bonds_start=%d bonds_end=%d" % (STEPS, seconds, bonds_start, bonds()), flush=True)
