#!/usr/bin/env python3
"""Packs the braking system descriptions of scripts/systems/ with the FMUs of target/fmu:
target/systems/osp/ (OspSystemStructure.xml beside all eight FMUs, for libcosim, which loads
an unpacked folder) and target/systems/Braking.ssp (SSP 1.0: SystemStructure.ssd at the
root, the FMUs and the parameter sets dry.ssv and wet.ssv in resources/). Called by
build_fmu.sh; needs no zip program."""
import os
import shutil
import sys
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SYSTEMS = os.path.join(HERE, "systems")


def main(fmu_dir, out):
    fmus = sorted(f for f in os.listdir(fmu_dir) if f.endswith(".fmu"))
    if "QuarterVehicle.fmu" not in fmus or len(fmus) < 2:
        sys.exit(f"pack_systems.py: {fmu_dir} lacks the FMUs: build them with ./build_fmu.sh")
    osp = os.path.join(out, "osp")
    shutil.rmtree(osp, ignore_errors=True)
    os.makedirs(osp)
    shutil.copy(os.path.join(SYSTEMS, "OspSystemStructure.xml"), osp)
    for f in fmus:
        shutil.copy(os.path.join(fmu_dir, f), osp)
    ssp = os.path.join(out, "Braking.ssp")
    with zipfile.ZipFile(ssp, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(os.path.join(SYSTEMS, "SystemStructure.ssd"), "SystemStructure.ssd")
        for road in ("dry", "wet"):
            z.write(os.path.join(SYSTEMS, f"{road}.ssv"), f"resources/{road}.ssv")
        for f in fmus:
            z.write(os.path.join(fmu_dir, f), f"resources/{f}")
    print(f"  {osp}/ (OspSystemStructure.xml and {len(fmus)} FMUs), {ssp}")


if __name__ == "__main__":
    main(os.path.join(ROOT, "target", "fmu"), os.path.join(ROOT, "target", "systems"))
