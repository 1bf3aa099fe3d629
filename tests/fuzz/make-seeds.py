#!/usr/bin/env python3
"""Writes the fuzz harnesses' seed corpus into tests/fuzz/corpus/<harness>/: small,
valid inputs of every kind each harness reads (plus a few typical near misses), from
which libFuzzer mutates. Deterministic; run it again after changing a seed here.
JPEG seeds are encoded with libturbojpeg (ctypes), the library gyrod decodes them with."""
import ctypes
import os
import shutil
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")


def put(harness, name, data):
    d = os.path.join(CORPUS, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def grey(w, h, seed=1):
    return bytes((x * 7 + y * 13 + seed * 31) % 256 for y in range(h) for x in range(w))


# ---- images -------------------------------------------------------------------------
def png(w, h, colour_type, bit_depth, raw_rows, palette=None):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bit_depth, colour_type, 0, 0, 0))
    if palette:
        out += chunk(b"PLTE", palette)
    out += chunk(b"IDAT", zlib.compress(b"".join(b"\x00" + r for r in raw_rows)))
    return out + chunk(b"IEND", b"")


def jpeg(w, h, pixels, channels):
    tj = ctypes.CDLL("libturbojpeg.so.0")
    tj.tjInitCompress.restype = ctypes.c_void_p
    handle = tj.tjInitCompress()
    buf = ctypes.POINTER(ctypes.c_ubyte)()
    size = ctypes.c_ulong(0)
    src = (ctypes.c_ubyte * len(pixels)).from_buffer_copy(pixels)
    pf, samp = (6, 3) if channels == 1 else (0, 2)  # TJPF_GRAY/TJSAMP_GRAY, TJPF_RGB/TJSAMP_420
    rc = tj.tjCompress2(ctypes.c_void_p(handle), src, w, w * channels, h, pf, ctypes.byref(buf), ctypes.byref(size),
                        samp, 85, 0)
    assert rc == 0, "tjCompress2 failed"
    data = bytes(buf[: size.value])
    tj.tjFree(buf)
    tj.tjDestroy(ctypes.c_void_p(handle))
    return data


def with_exif_orientation(jpg, orientation):
    tiff = b"MM\x00\x2a\x00\x00\x00\x08" + struct.pack(">H", 1) + struct.pack(">HHIHH", 0x0112, 3, 1, orientation, 0)
    tiff += b"\x00\x00\x00\x00"
    app1 = b"Exif\x00\x00" + tiff
    return jpg[:2] + b"\xff\xe1" + struct.pack(">H", len(app1) + 2) + app1 + jpg[2:]


def images():
    g = grey(16, 12)
    rows = [g[y * 16:(y + 1) * 16] for y in range(12)]
    put("png_decoder", "grey8.png", png(16, 12, 0, 8, rows))
    put("png_decoder", "rgb8.png", png(16, 12, 2, 8, [bytes(b for v in r for b in (v, 255 - v, v // 2)) for r in rows]))
    put("png_decoder", "grey16.png", png(16, 12, 0, 16, [bytes(b for v in r for b in (v, v)) for r in rows]))
    put("png_decoder", "palette.png", png(16, 12, 3, 8, [bytes(v % 4 for v in r) for r in rows],
                                          palette=bytes([0, 0, 0, 255, 0, 0, 0, 255, 0, 255, 255, 255])))
    put("png_decoder", "grey-alpha.png", png(16, 12, 4, 8, [bytes(b for v in r for b in (v, 200)) for r in rows]))
    jg = jpeg(16, 12, g, 1)
    put("jpeg_decoder", "grey.jpg", jg)
    put("jpeg_decoder", "colour.jpg", jpeg(16, 12, bytes(b for v in g for b in (v, 255 - v, v // 2)), 3))
    put("jpeg_decoder", "exif-orientation-6.jpg", with_exif_orientation(jg, 6))
    put("pnm_decoder", "p5.pgm", b"P5\n16 12\n255\n" + g)
    put("pnm_decoder", "p5-16bit.pgm", b"P5\n16 12\n65535\n" + bytes(b for v in g for b in (v, v)))
    put("pnm_decoder", "p2.pgm", b"P2\n# a comment\n4 3\n255\n" + b" ".join(str(v).encode() for v in g[:12]) + b"\n")
    put("pnm_decoder", "p6.ppm", b"P6\n4 3\n255\n" + bytes(range(36)))
    put("pnm_decoder", "p3.ppm", b"P3\n2 2\n15\n" + b" ".join(str(v % 16).encode() for v in range(12)) + b"\n")
    cam = jpeg(64, 48, grey(64, 48, 3), 1)
    put("camera_buffer_decoder", "grey.bin", b"\x00" + grey(64, 48))
    put("camera_buffer_decoder", "yuyv.bin", b"\x01" + bytes(b for v in grey(64, 48) for b in (v, 128)))
    put("camera_buffer_decoder", "mjpeg.bin", b"\x02" + cam)
    put("camera_buffer_decoder", "mjpeg-cut.bin", b"\x02" + cam[: len(cam) // 2])
    return cam


# ---- recordings (docs/recording-format.md) --------------------------------------------
def recording(metadata, frames):
    meta = metadata.encode()
    out = b"GYRODREC" + struct.pack("<II", 1, len(meta)) + meta + struct.pack("<I", zlib.crc32(meta) & 0xFFFFFFFF)
    for f in frames:
        fourcc, w, h, bpl, payload, seq, t_us = f
        head = struct.pack("<IIIIIIIIIIqqqqI", 0x4D524647, 80, fourcc, w, h, bpl, len(payload), 0x2000 | 0x00010000, seq,
                           0, 0, 0, seq, t_us, zlib.crc32(payload) & 0xFFFFFFFF)
        head += struct.pack("<I", zlib.crc32(head) & 0xFFFFFFFF)
        assert len(head) == 80
        out += head + payload
    return out


def recordings(cam):
    grey_fourcc = struct.unpack("<I", b"GREY")[0]
    mjpg_fourcc = struct.unpack("<I", b"MJPG")[0]
    g = grey(16, 12)
    two = recording('{"format":{"fps":25,"size_image":192}}',
                    [(grey_fourcc, 16, 12, 16, g, 0, 0), (grey_fourcc, 16, 12, 16, grey(16, 12, 2), 1, 40000)])
    put("recording_reader", "grey-two-frames.gyrodrec", two)
    put("recording_reader", "mjpeg-one-frame.gyrodrec",
        recording('{"format":{"pixelformat":"MJPG"}}', [(mjpg_fourcc, 64, 48, 0, cam, 5, 1000000)]))
    put("recording_reader", "truncated.gyrodrec", two[: len(two) - 50])
    put("recording_reader", "header-only.gyrodrec", recording("{}", []))


# ---- text -----------------------------------------------------------------------------
def texts():
    lines = {
        "status": '{"class":"STATUS","tag":"s1"}',
        "watch": '{"class":"WATCH","decimate":25}',
        "start": '{"class":"START","kind":"gyro","alpha_s":307.2,"alpha_s_sigma":0.001,"note":"station 4"}',
        "stop": '{"class":"STOP","z":12.5,"z_sigma":0.0005}',
        "annotate": '{"class":"ANNOTATE","id":"20250301-101502-gyro","w1k":0.0133,"w1k_sigma":1e-6}',
        "results": '{"class":"RESULTS","last":3}',
        "export": '{"class":"EXPORT","gyro1":"20250301-101502-gyro","tape_zero":"20250301-100000-tape-zero"}',
        "record": '{"class":"RECORD","file":"mount-check","seconds":60,"start":"gyro","alpha_s":1.5}',
        "record-stop": '{"class":"RECORD","enable":false}',
        "snapshot": '{"class":"SNAPSHOT","file":"frame"}',
        "nested": '{"class":"START","kind":"gyro","alpha_s":[[[1]]]}',
        "escapes": '{"class":"STOP","note":"\\u00e9\\u0000\\ud83d\\ude00"}',
    }
    for name, line in lines.items():
        put("request", name + ".json", line)
    os.makedirs(os.path.join(CORPUS, "config_loader"), exist_ok=True)
    shutil.copy(os.path.join(HERE, "..", "..", "config", "gyrod.toml"), os.path.join(CORPUS, "config_loader"))
    put("config_loader", "camera.toml",
        '[source]\nuri = "v4l2:/dev/video0"\n[camera]\nformat = "MJPG"\nwidth_px = 640\nheight_px = 480\n'
        '[scale]\nzero_px = 312.5\npx_per_incr = 15.6\nsign = -1\n[pointer]\nrows = [240, 330]\n')
    put("config_loader", "replay.toml",
        '[source]\nuri = "replay:/var/lib/gyrod/recordings/a.gyrodrec"\nspeed = "max"\nfaults = "unplug@100:0.5"\n'
        '[fit.gyro]\nomega_rad_s = 0.0139\nomega_sigma_rad_s = 1e-5\n[socket]\nmode = 0o660\nmax_requests_per_s = 50\n')
    put("config_loader", "sim.toml", '[sim]\npreset = "tape-zero"\nscene = "hard"\nfps = 12.5\nspeed = 10\n')
    put("image_sequence_reader", "numbered.csv", "file,t\n000000.png,0\n000001.png,0.04\n000003.png,0.12\n")
    put("image_sequence_reader", "bom-crlf.csv", "\ufefffile,t\r\nimg/a.jpg,1.5\r\nimg/b.jpg,2.25\r\n")
    put("image_sequence_reader", "epoch.csv", "file,t\nx,1700000000.04\ny,1700000000.08\n")


def main():
    shutil.rmtree(CORPUS, ignore_errors=True)
    os.makedirs(CORPUS)
    cam = images()
    recordings(cam)
    texts()
    total = sum(len(files) for _, _, files in os.walk(CORPUS))
    print(f"make-seeds: {total} seeds in {CORPUS}")


if __name__ == "__main__":
    main()
