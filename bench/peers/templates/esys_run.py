# Written by bench/peers/peers.py from bench/peers/templates/esys_run.py (run with
# mpirun -np @WORKERS@+1 esysparticle THIS). Units mm-kg-s (PEERS.md): lengths mm, forces kg mm/s^2,
# stiffnesses kg/s^2 = N/m. The shared specimen and its bond list (tag 0) come from @GEO@.
import time
from esys.lsm import *
from esys.lsm.util import Vec3, BoundingBox

N = @N@                      # read from the file: sim.getNumParticles() hangs (PEERS.md)
STEPS, WARMUP = @STEPS@, @WARMUP@
sim = LsmMpi(numWorkerProcesses=@WORKERS@, mpiDimList=[@WORKERS@, 1, 1])
sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * @RMAX@, verletDist=@SKIN@)
sim.setNumTimeSteps(WARMUP + STEPS)
sim.setTimeStepSize(@DT@)
if @DIM@ == 2:
    sim.force2dComputations(True)
sim.setSpatialDomain(BoundingBox(@LO@, @HI@))
sim.readGeometry("@GEO@")
sim.setParticleDensity(tag=0, mask=-1, Density=@DENSITY@)   # kg/mm^3 (2D: 1 mm thick discs)

axis = @AX@
def along(v):
    e = [0.0, 0.0, 0.0]
    e[axis] = v
    return Vec3(e[0], e[1], e[2])

lo, hi = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
lo[axis], hi[axis] = @WLO@, @WHI@
sim.createWall(name="bottom", posn=Vec3(lo[0], lo[1], lo[2]), normal=along(1.0))
sim.createWall(name="top", posn=Vec3(hi[0], hi[1], hi[2]), normal=along(-1.0))
sim.createInteractionGroup(NRotElasticWallPrms(name="bottom_repel", wallName="bottom", normalK=@KN@))
sim.createInteractionGroup(NRotElasticWallPrms(name="top_repel", wallName="top", normalK=@KN@))
# Bonds: normal and shear springs kn = ks, torsion and bending springs (0 for the force-only bond), break by
# force and moment (moments out of reach for the force-only bond).
sim.createInteractionGroup(RotBondPrms(name="bonds", normalK=@KN@, shearK=@KN@, torsionK=@KT@, bendingK=@KB@,
                                       normalBrkForce=@BRK@, shearBrkForce=@BRK@, torsionBrkForce=@BRK_T@,
                                       bendingBrkForce=@BRK_B@, tag=0, scaling=False))
sim.createInteractionGroup(RotFrictionPrms(name="friction", normalK=@KN@, dynamicMu=@MU@, staticMu=@MU@,
                                           shearK=@KN@, scaling=False))
sim.createExclusion(interactionName1="bonds", interactionName2="friction")
sim.createInteractionGroup(LocalDampingPrms(name="damping", viscosity=@DAMPING@))
sim.createInteractionGroup(RotLocalDampingPrms(name="rotdamping", viscosity=@DAMPING@))
# The bonds left after the last step (one sum; the timed steps write nothing).
sim.createFieldSaver(InteractionScalarFieldSaverPrms(interactionName="bonds", fieldName="count", fileName="@COUNT@",
                                                     fileFormat="SUM", beginTimeStep=WARMUP + STEPS,
                                                     endTimeStep=WARMUP + STEPS, timeStepIncr=1))


class Platens(Runnable):
    """Moves both walls inward by v dt before every step."""
    def __init__(self):
        Runnable.__init__(self)

    def run(self):
        sim.moveWallBy("bottom", along(@STEP_MOVE@))
        sim.moveWallBy("top", along(-@STEP_MOVE@))


class Clock(Runnable):
    """Wall clock after WARMUP steps and after the last one (no output in between)."""
    def __init__(self):
        Runnable.__init__(self)
        self.done = 0
        self.t0 = None

    def run(self):
        self.done += 1
        if self.done == WARMUP:
            self.t0 = time.time()
        elif self.done == WARMUP + STEPS:
            print("ESYS_TIMED steps=%d seconds=%.6f" % (STEPS, time.time() - self.t0), flush=True)


platens, clock = Platens(), Clock()   # keep the Python objects alive while the simulation runs
sim.addPreTimeStepRunnable(platens)
sim.addPostTimeStepRunnable(clock)
sim.run()

