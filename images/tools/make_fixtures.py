"""Make the test fixtures with OpenEXR's own codec (run once; tests never call it).

Crops two Blender studio-light maps, re-encodes them with OpenEXR, and stores
OpenEXR's decode of each lossy (DWA) fixture as an uncompressed HALF EXR next to it.
Also writes OpenEXR's per-channel statistics of the full maps (for the report only).
"""
import json, sys, OpenEXR, numpy as np

SRC = "/usr/share/blender/datafiles/studiolights/world/"
OUT = sys.argv[1]
C = OpenEXR

def load(name):
    f = C.File(SRC + name + ".exr")
    return f.channels()["RGB"].pixels  # (h, w, 3) float32

def write(path, rgb, comp, dtype=np.float16, extra=None):
    header = {"compression": comp, "type": C.scanlineimage}
    if extra:
        header.update(extra)
    chans = {n: np.ascontiguousarray(rgb[:, :, i].astype(dtype)) for i, n in enumerate("RGB")}
    C.File(header, chans).write(path)

def decoded_half(path):
    ch = C.File(path, separate_channels=True).channels()
    return np.stack([ch[n].pixels.astype(np.float16) for n in "RGB"], axis=-1)

# Crops: 72 x 40 (not a multiple of 8; 40 lines gives DWAA two 32-line chunks).
crops = {
    "courtyard": (load("courtyard")[230:270, 500:572], 45.0),
    "sunset": (load("sunset")[200:240, 300:372], 300.0),
}
for name, (rgb, level) in crops.items():
    for tag, comp in (("dwaa", C.DWAA_COMPRESSION), ("dwab", C.DWAB_COMPRESSION)):
        p = f"{OUT}/{name}_{tag}.exr"
        write(p, rgb, comp, extra={"dwaCompressionLevel": level})
        write(f"{OUT}/{name}_{tag}_ref.exr", decoded_half(p).astype(np.float32), C.NO_COMPRESSION)
# The real maps are FLOAT channels: one DWAB fixture with FLOAT input too.
rgb = crops["sunset"][0]
write(f"{OUT}/sunset_dwab_float.exr", rgb, C.DWAB_COMPRESSION, np.float32, {"dwaCompressionLevel": 300.0})
write(f"{OUT}/sunset_dwab_float_ref.exr", decoded_half(f"{OUT}/sunset_dwab_float.exr").astype(np.float32), C.NO_COMPRESSION)

# An alpha channel (DWA codes it with its RLE scheme) beside R, G, B; and a lone luminance
# channel Y (lossy, but outside an RGB triple). References hold what OpenEXR decodes.
rgb, level = crops["courtyard"]
alpha = np.linspace(0.0, 1.0, rgb.shape[1], dtype=np.float32)[None, :].repeat(rgb.shape[0], 0)
alpha[::3] = 1.0  # runs for the RLE scheme
header = {"compression": C.DWAB_COMPRESSION, "type": C.scanlineimage, "dwaCompressionLevel": level}
chans = {n: rgb[:, :, i].astype(np.float16) for i, n in enumerate("RGB")}
chans["A"] = alpha.astype(np.float16)
C.File(header, chans).write(f"{OUT}/courtyard_rgba_dwab.exr")
write(f"{OUT}/courtyard_rgba_dwab_ref.exr", decoded_half(f"{OUT}/courtyard_rgba_dwab.exr").astype(np.float32), C.NO_COMPRESSION)
grey = np.ascontiguousarray(crops["sunset"][0][:, :, 1].astype(np.float16))
C.File({"compression": C.DWAB_COMPRESSION, "type": C.scanlineimage}, {"Y": grey}).write(f"{OUT}/sunset_grey_dwab.exr")
y = C.File(f"{OUT}/sunset_grey_dwab.exr", separate_channels=True).channels()["Y"].pixels
C.File({"compression": C.NO_COMPRESSION, "type": C.scanlineimage}, {"Y": y.astype(np.float16)}).write(f"{OUT}/sunset_grey_dwab_ref.exr")

# Lossless fixtures of one crop: every codec must reproduce these halves exactly.
rgb = crops["courtyard"][0]
for tag, comp in (("none", C.NO_COMPRESSION), ("rle", C.RLE_COMPRESSION), ("zips", C.ZIPS_COMPRESSION),
                  ("zip", C.ZIP_COMPRESSION), ("piz", C.PIZ_COMPRESSION)):
    write(f"{OUT}/courtyard_{tag}.exr", rgb, comp)
write(f"{OUT}/courtyard_zip_float.exr", rgb, C.ZIP_COMPRESSION, np.float32)
write(f"{OUT}/courtyard_zip_decreasing.exr", rgb, C.ZIP_COMPRESSION, extra={"lineOrder": C.DECREASING_Y})
write(f"{OUT}/courtyard_zip_window.exr", rgb, C.ZIP_COMPRESSION,
      extra={"dataWindow": (np.array([-5, 100], np.int32), np.array([66, 139], np.int32))})

# A ramp of 16640 distinct half bit patterns in one 32-line chunk: more than 2^14 distinct
# values in a chunk send PIZ to its 16-bit wavelet. The ZIP copy is the expected result.
ramp = np.arange(520 * 32, dtype=np.uint16).view(np.float16).reshape(32, 520)
for tag, comp in (("piz", C.PIZ_COMPRESSION), ("zip", C.ZIP_COMPRESSION)):
    C.File({"compression": comp, "type": C.scanlineimage}, {"Y": ramp.copy()}).write(f"{OUT}/ramp_{tag}.exr")

stats = {}
for name in ("city", "courtyard", "forest", "interior", "night", "studio", "sunrise", "sunset"):
    px = load(name).astype(np.float64)
    stats[name] = {c: [float(px[:, :, i].min()), float(px[:, :, i].max()), float(px[:, :, i].mean())]
                   for i, c in enumerate("RGB")}
json.dump(stats, open(f"{OUT}/../tools/openexr_stats.json", "w"), indent=1)
