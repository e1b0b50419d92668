#!/usr/bin/env python3
"""Checks of the board files (board/, docs/board.md) that run without Vivado (CTest board_*).

  check_board.py tcl     --board B --tclsh T --build-dir D --work W
  check_board.py regmap  --tclsh T --build-dir D --work W
  check_board.py sources --tclsh T --build-dir D --work W --cmake-sources FILE
  check_board.py dtc     --tclsh T --build-dir D --work W [--dtc DTC --fdtoverlay F --fdtget G]

tcl      runs board/B/create_project.tcl in board/test/vivado_stub.tcl (Tcl stand-ins for the
         Vivado commands, which check the block design as it is built) with the default options
         and with each option changed, and checks the record of each run: the register
         window's address and size (2^address_bits of rtl/kpa_regmap.json, at least 4 KiB),
         the masters on their HP ports, the video source, MaxLevels, the pattern files, the
         constraint's period, the files -build writes; and that bad options fail.
regmap   the numbers the board files and docs/board.md state against rtl/kpa_regmap.json and
         the Tcl address map: the wrapper's register address width, each .dtso's UIO node
         (reg[0] = the register window, reg[1] = the reserved region, the interrupt, the
         bitstream name, the clock rate, the AFI widths), each kpa_reserved_memory.dtsi, the
         tables of docs/board.md (address map, register offsets and values), its mem= and its
         kpaccel flags (sw/cli/cmd_detect.cc, sw/cli/detect_options.cc).
sources  the SystemVerilog files the Tcl adds equal KPA_RTL_ACCEL_SOURCES of rtl/accel.cmake
         (FILE: one path a line, written by board/CMakeLists.txt) less the .vlt waivers, in
         order; kpa_accel's Pattern* parameters, the wrapper's and the Tcl's agree, and the
         pattern files are those rtl/accel.cmake passes to the Verilator model.
dtc      each .dtso compiles (dtc -@), applies to a base tree with the labels it needs
         (fdtoverlay), and the applied UIO node reads back (fdtget) as the Tcl address map
         says; each kpa_reserved_memory.dtsi compiles and reads back the same region.
Exit status 0 when every check holds, 1 with a message for each that does not.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

BOARD_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(BOARD_DIR)
BOARDS = ("pynq_z2", "kv260")
DOC = os.path.join(REPO, "docs", "board.md")
STUB = os.path.join(BOARD_DIR, "test", "vivado_stub.tcl")

errors = []


def check(cond, msg):
    if not cond:
        errors.append(msg)
    return cond


def read(path):
    with open(path) as f:
        return f.read()


def regmap():
    return json.load(open(os.path.join(REPO, "rtl", "kpa_regmap.json")))


def register_window(address_bits):
    return max(4096, 1 << address_bits)


def run_stub(args, tclsh, work, name, script_args, board_parts=None, expect_ok=True):
    """Runs a board script in the stub; returns (record or None, output)."""
    proj = os.path.join(work, name)
    record = os.path.join(work, name + ".json")
    for p in (proj, record):
        if os.path.isdir(p):
            shutil.rmtree(p)
        elif os.path.exists(p):
            os.remove(p)
    cmd = [tclsh, STUB, "run"]
    if board_parts is not None:
        cmd += ["-board-parts", board_parts]
    cmd += [record, os.path.join(BOARD_DIR, args.board_name, "create_project.tcl"),
            "-proj_dir", proj, "-build_dir", args.build_dir] + script_args
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if expect_ok:
        if not check(p.returncode == 0, "%s %s failed in the stub:\n%s" % (
                args.board_name, " ".join(script_args), p.stdout)):
            return None, p.stdout
        return json.load(open(record)), p.stdout
    check(p.returncode != 0, "%s %s should have failed in the stub; it printed:\n%s" % (
        args.board_name, " ".join(script_args), p.stdout))
    return None, p.stdout


def num(s):
    return int(str(s), 0)


def kpa_reg_assignment(rec):
    found = [a for a in rec["addresses"] if a["segment"] == "kpa/s_axil/reg0"]
    return found[0] if len(found) == 1 else None


# ---- tcl --------------------------------------------------------------------------------

def check_record(rec, label, levels, video, clock_mhz, build, build_dir):
    rm = regmap()
    b = rec["board"]
    o = rec["options"]
    where = "%s (%s)" % (b.get("name", "?"), label)
    # The register window, from the JSON, at the board's base.
    a = kpa_reg_assignment(rec)
    if check(a is not None, "%s: kpa/s_axil/reg0 is not assigned exactly once" % where):
        check(a["space"] == "ps/Data", "%s: the registers are assigned in %s, not the PS's "
              "address space ps/Data" % (where, a["space"]))
        check(a["offset"] != "auto" and num(a["offset"]) == num(b["reg_base"]),
              "%s: registers at %s, the board's reg_base is %s" % (where, a["offset"],
                                                                   b["reg_base"]))
        want = register_window(rm["address_bits"])
        check(a["range"] != "auto" and num(a["range"]) == want,
              "%s: register window of %s bytes; rtl/kpa_regmap.json's address_bits %d "
              "gives %d" % (where, a["range"], rm["address_bits"], want))
    # The masters on their own HP ports, onto DRAM.
    for space, port in (("kpa/m_axi", "HP0"), ("kpa/m_axi1", "HP1")):
        segs = [x["segment"] for x in rec["addresses"] if x["space"] == space]
        check(segs and all(port in s and "DDR" in s for s in segs),
              "%s: %s is assigned %s, not %s's DDR segments" % (where, space, segs, port))
    cells = rec["cells"]
    nets = rec["interface_nets"]
    kpa = cells.get("kpa", {})
    check(kpa.get("reference") == "kpa_accel_bd", "%s: no kpa_accel_bd cell 'kpa'" % where)
    cfg = kpa.get("config", {})
    check(cfg.get("CONFIG.MaxLevels") == str(levels),
          "%s: MaxLevels %s, expected %s" % (where, cfg.get("CONFIG.MaxLevels"), levels))
    for k, v in cfg.items():
        if k.startswith("CONFIG.PatternFile"):
            check(os.path.dirname(v) == os.path.join(build_dir, "generated-rtl")
                  and os.path.exists(v), "%s: %s = %s is not a generated file of %s" % (
                      where, k, v, build_dir))
    check(nets.get("kpa/s_axil", "").startswith("ctrl/"),
          "%s: kpa/s_axil is not on the ctrl smartconnect" % where)
    check(("vdma" in cells) == (video == "vdma"), "%s: VDMA cell present: %s" % (
        where, "vdma" in cells))
    check(("tpg" in cells) == (video == "tpg"), "%s: test pattern cell present: %s" % (
        where, "tpg" in cells))
    source = {"vdma": "vdma/M_AXIS_MM2S", "tpg": "tpg/m_axis", "none": None}[video]
    check(nets.get("kpa/s_axis") == source, "%s: kpa/s_axis is driven by %s, expected %s" % (
        where, nets.get("kpa/s_axis"), source))
    if video == "vdma":
        a = [x for x in rec["addresses"] if x["segment"] == "vdma/S_AXI_LITE/Reg"]
        check(len(a) == 1 and num(a[0]["offset"]) == num(b["vdma_base"]),
              "%s: the VDMA registers are not at vdma_base %s" % (where, b["vdma_base"]))
        segs = [x["segment"] for x in rec["addresses"] if x["space"] == "vdma/Data_MM2S"]
        check(segs and all("HP2" in s for s in segs), "%s: the VDMA reads through %s, not HP2"
              % (where, segs))
    # The files: the RTL and generated packages exist, the module-reference tops, the XDC.
    files = rec["files"]
    src = [f["path"] for f in files if f["fileset"] == "sources_1"]
    for f in src:
        check(os.path.exists(f), "%s: adds %s, which does not exist" % (where, f))
    sv = [f for f in src if f.endswith(".sv")]
    check(len(sv) > 20 and all(f.startswith(os.path.join(REPO, "rtl")) or
                               f.startswith(os.path.join(build_dir, "generated-rtl"))
                               for f in sv),
          "%s: the SystemVerilog sources are not those of rtl/ and generated-rtl/" % where)
    for top in ("kpa_accel_bd.v", "kpa_tpg.v"):
        check(os.path.join(BOARD_DIR, "common", top) in src, "%s: %s not added" % (where, top))
    check(rec["fileset_props"].get("sources_1", {}).get("verilog_define") == "SYNTHESIS",
          "%s: sources_1 does not define SYNTHESIS" % where)
    check(rec["fileset_props"].get("sources_1", {}).get("top") == "kpa_bd_wrapper",
          "%s: the top is not kpa_bd_wrapper" % where)
    xdc = [f["path"] for f in files if f["fileset"] == "constrs_1"]
    if check(len(xdc) == 1, "%s: constraints %s, expected one XDC" % (where, xdc)):
        m = re.search(r"create_clock -period ([0-9.]+) -name \S+ \[get_pins \{([^}]*)\}\]",
                      read(xdc[0]))
        if check(m is not None, "%s: %s has no create_clock on a pin" % (where, xdc[0])):
            check(abs(float(m.group(1)) - 1000.0 / clock_mhz) < 0.0005,
                  "%s: clock period %s ns, -clock_mhz %s asks for %.3f" % (
                      where, m.group(1), clock_mhz, 1000.0 / clock_mhz))
            check(m.group(2) == b["clock_pin"], "%s: the XDC constrains %s, the PS clock pin "
                  "is %s" % (where, m.group(2), b["clock_pin"]))
    check(o["clock_mhz"] == str(clock_mhz) or float(o["clock_mhz"]) == clock_mhz,
          "%s: clock %s MHz, expected %s" % (where, o["clock_mhz"], clock_mhz))
    stem = "kpa_" + b["name"]
    outs = [os.path.basename(p) for p in rec["outputs"]]
    want = [stem + ".bit.bin", stem + ".xsa", "utilization.txt", "timing_summary.txt"]
    if build:
        for w in want:
            check(w in outs, "%s: -build does not write %s (writes %s)" % (where, w, outs))
        out_dir = os.path.join(o["proj_dir"], "out")
        for w in (stem + ".bit", stem + ".hwh"):
            check(os.path.exists(os.path.join(out_dir, w)), "%s: -build leaves no %s" % (
                where, w))
    else:
        check(not outs, "%s: writes %s without -build" % (where, outs))
    check(os.path.exists(os.path.join(o["proj_dir"], "address_map.txt")),
          "%s: no address_map.txt" % where)


def cmd_tcl(args):
    b = args.board_name
    board_default = read(os.path.join(BOARD_DIR, b, "create_project.tcl"))
    m = re.search(r"^\s*part (\S+)", board_default, re.M)
    part = m.group(1) if m else "?"
    variants = [
        ("default", [], {}, 4, "vdma", 100, False),
        ("tpg", ["-video", "tpg", "-tpg_size", "1280x720"], {}, 4, "tpg", 100, False),
        ("none-8-levels", ["-video", "none", "-levels", "8"], {}, 8, "none", 100, False),
        ("build-50mhz", ["-levels", "2", "-clock_mhz", "50", "-build"], {}, 2, "vdma", 50, True),
    ]
    for label, extra, _, levels, video, mhz, build in variants:
        rec, _ = run_stub(args, args.tclsh, args.work, label, extra)
        if rec is not None:
            check_record(rec, label, levels, video, mhz, build, args.build_dir)
            if label == "tpg":
                tcfg = rec["cells"]["tpg"]["config"]
                check(tcfg.get("CONFIG.Width") == "1280" and tcfg.get("CONFIG.Height") == "720",
                      "%s: -tpg_size 1280x720 gives %s" % (b, tcfg))
            if label == "default":
                check(rec["project"].get("board_part") is None,
                      "%s: a board part is set with no board files installed" % b)
                check(rec["project"]["part"] == part, "%s: part %s, expected %s" % (
                    b, rec["project"]["part"], part))
    # With the board files installed, auto uses them, and the preset is applied.
    bp = {"pynq_z2": "tul.com.tw:pynq-z2:part0:1.0", "kv260": "xilinx.com:kv260_som:part0:1.4"}[b]
    rec, _ = run_stub(args, args.tclsh, args.work, "board-part", [], board_parts=bp)
    if rec is not None:
        check(rec["project"].get("board_part") == bp, "%s: installed board part %s not used "
              "(%s)" % (b, bp, rec["project"].get("board_part")))
    # Another part: the board files are not applied.
    other = {"pynq_z2": "xc7z020clg484-1", "kv260": "xck26-sfvc784-2LVI-i"}[b]
    rec, _ = run_stub(args, args.tclsh, args.work, "other-part", ["-part", other],
                      board_parts=bp)
    if rec is not None:
        check(rec["project"]["part"] == other and rec["project"].get("board_part") is None,
              "%s: -part %s gives part %s, board part %s" % (
                  b, other, rec["project"]["part"], rec["project"].get("board_part")))
    for bad in (["-levels", "0"], ["-levels", "9"], ["-video", "hdmi"], ["-clock_mhz", "x"],
                ["-tpg_size", "10x10"], ["-frobnicate"], ["-levels"]):
        run_stub(args, args.tclsh, args.work, "bad", bad, expect_ok=False)
    _, out = run_stub(args, args.tclsh, args.work, "help", ["-help"])
    check("-levels N" in out and "-build" in out, "%s: -help prints no usage" % b)


# ---- dts parsing ------------------------------------------------------------------------

def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def dts_node(text, name):
    """(unit address, body, cells) of the node name@unit: body is the text inside its
    braces, cells the #address-cells and #size-cells in force (the last ones set before)."""
    m = re.search(r"(?:\w+:\s*)?" + re.escape(name) + r"@([0-9a-fA-F]+)\s*\{", text)
    if not m:
        return None
    depth = 1
    i = m.end()
    while depth and i < len(text):
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        i += 1
    before = text[:m.start()]
    ac = re.findall(r"#address-cells\s*=\s*<\s*(\d+)\s*>", before)
    sc = re.findall(r"#size-cells\s*=\s*<\s*(\d+)\s*>", before)
    cells = (int(ac[-1]) if ac else 2, int(sc[-1]) if sc else 1)
    return int(m.group(1), 16), text[m.end():i - 1], cells


def dts_prop(body, name):
    m = re.search(r"(?<![\w#,-])" + re.escape(name) + r"\s*=\s*([^;]*);", body)
    return m.group(1).strip() if m else None


def dts_cells(value):
    return [int(x, 0) for x in re.findall(r"0x[0-9a-fA-F]+|\d+",
                                          " ".join(re.findall(r"<([^>]*)>", value or "")))]


def dts_reg(body, cells):
    vals = dts_cells(dts_prop(body, "reg"))
    n = cells[0] + cells[1]
    out = []
    for i in range(0, len(vals) - n + 1, n):
        addr = 0
        for c in vals[i:i + cells[0]]:
            addr = (addr << 32) | c
        size = 0
        for c in vals[i + cells[0]:i + n]:
            size = (size << 32) | c
        out.append((addr, size))
    return out


def doc_table(text, header_first_cells):
    """Rows (lists of cells) of the Markdown table whose header row starts with these."""
    def split(row):
        row = row.strip().strip("|").replace("\\|", "\x00")
        return [c.strip().replace("\x00", "|") for c in row.split("|")]
    lines = text.splitlines()
    for i, line in enumerate(lines):
        cells = split(line)
        if line.strip().startswith("|") and cells[:len(header_first_cells)] == header_first_cells:
            rows = []
            for row in lines[i + 2:]:
                if not row.strip().startswith("|"):
                    break
                rows.append(split(row))
            return rows
    return None


def first_number(cell):
    m = re.search(r"0x[0-9A-Fa-f_]+", cell)
    return int(m.group(0).replace("_", ""), 16) if m else None


def size_in_cell(cell):
    m = re.search(r"(\d+)\s*(KiB|MiB|GiB)", cell)
    if not m:
        return None
    return int(m.group(1)) << {"KiB": 10, "MiB": 20, "GiB": 30}[m.group(2)]


# ---- regmap -----------------------------------------------------------------------------

def cmd_regmap(args):
    rm = regmap()
    bits = rm["address_bits"]
    regs = {}
    for r in rm["registers"]:
        regs[r["name"]] = int(r["offset"], 16)
    # The wrapper's register address is address_bits wide.
    wrapper = read(os.path.join(BOARD_DIR, "common", "kpa_accel_bd.v"))
    for port in ("s_axil_awaddr", "s_axil_araddr"):
        m = re.search(r"input\s+wire\s+\[(\d+):0\]\s+" + port + r"\b", wrapper)
        check(m and int(m.group(1)) + 1 == bits, "kpa_accel_bd.v: %s is %s bits, "
              "rtl/kpa_regmap.json's address_bits is %d" % (
                  port, int(m.group(1)) + 1 if m else "?", bits))
    m = re.search(r"PROTOCOL AXI4LITE, DATA_WIDTH 32, ADDR_WIDTH (\d+)", wrapper)
    check(m and int(m.group(1)) == bits, "kpa_accel_bd.v: s_axil ADDR_WIDTH %s, address_bits "
          "%d" % (m.group(1) if m else "?", bits))

    defaults = {k: int(v) for k, v in re.findall(r"parameter\s+integer\s+(\w+)\s*=\s*(\d+)",
                                                  wrapper)}
    doc = read(DOC)
    records = {}
    for b in BOARDS:
        args.board_name = b
        rec, _ = run_stub(args, args.tclsh, args.work, "regmap-" + b, [])
        if rec is None:
            continue
        records[b] = rec
        board = rec["board"]
        a = kpa_reg_assignment(rec)
        reg_base, reg_size = num(a["offset"]), num(a["range"])
        mem_base, mem_bytes = num(board["mem_base"]), num(board["mem_bytes"])
        ddr_base, ddr_bytes = num(board["ddr_base"]), num(board["ddr_bytes"])
        check(reg_size >= 1 << bits, "%s: register window %d < 2^%d" % (b, reg_size, bits))
        check(ddr_base <= mem_base and mem_base + mem_bytes <= ddr_base + ddr_bytes,
              "%s: the device memory %#x+%#x is outside DDR %#x+%#x" % (
                  b, mem_base, mem_bytes, ddr_base, ddr_bytes))
        check(mem_base % (1 << 20) == 0 and mem_bytes % (1 << 20) == 0,
              "%s: the device memory is not MiB-aligned" % b)
        # The overlay's UIO node.
        path = os.path.join(BOARD_DIR, b, "kpa_%s.dtso" % b)
        dts = strip_comments(read(path))
        node = dts_node(dts, "kpa-accel")
        if check(node is not None, "%s: no kpa-accel@... node" % path):
            unit, body, cells = node
            reg = dts_reg(body, cells)
            check(dts_prop(body, "compatible") == '"generic-uio"',
                  "%s: kpa-accel is not compatible \"generic-uio\"" % path)
            check(unit == reg_base, "%s: unit address %#x, registers at %#x" % (
                path, unit, reg_base))
            check(len(reg) == 2, "%s: reg has %d entries; the mmio backend needs two (UIO map 0 "
                  "registers, map 1 device memory)" % (path, len(reg)))
            if len(reg) == 2:
                check(reg[0] == (reg_base, reg_size), "%s: reg[0] = %#x+%#x, the Tcl assigns "
                      "%#x+%#x" % (path, reg[0][0], reg[0][1], reg_base, reg_size))
                check(reg[0][1] >= 1 << bits, "%s: reg[0] is smaller than the register map" %
                      path)
                check(reg[1] == (mem_base, mem_bytes), "%s: reg[1] = %#x+%#x, the board's "
                      "device memory is %#x+%#x" % (path, reg[1][0], reg[1][1], mem_base,
                                                     mem_bytes))
            irq = dts_cells(dts_prop(body, "interrupts"))
            check(irq == [0, num(board["irq_spi"]), 4], "%s: interrupts %s, expected <0 %s 4> "
                  "(%s, level high)" % (path, irq, board["irq_spi"], board["irq_name"]))
        fw = re.search(r'firmware-name\s*=\s*"([^"]+)"', dts)
        check(fw and fw.group(1) == "kpa_%s.bit.bin" % b, "%s: firmware-name %s, -build "
              "writes kpa_%s.bit.bin" % (path, fw.group(1) if fw else None, b))
        rate = dts_cells(dts_prop(dts, "assigned-clock-rates"))
        check(rate == [int(float(board["clock_mhz"]) * 1e6)], "%s: assigned-clock-rates %s, "
              "the default clock is %s MHz" % (path, rate, board["clock_mhz"]))
        ps_cfg = rec["cells"]["ps"]["config"]
        if b == "kv260":
            # AFI widths: 0 = 128 bits, 1 = 64, 2 = 32 (HP ports); register 14: HPM0/1_FPD.
            w = int(board["port_width"])
            afi = dict(zip(*[iter(dts_cells(dts_prop(dts, "config-afi")))] * 2))
            code = {128: 0, 64: 1, 32: 2}[w]
            for gp, regs_afi in (("2", (4, 5)), ("3", (6, 7)), ("4", (8, 9))):
                check(ps_cfg.get("CONFIG.PSU__SAXIGP%s__DATA_WIDTH" % gp) == str(w),
                      "kv260: S_AXI_GP%s is not %d bits wide" % (gp, w))
                for r in regs_afi:
                    check(afi.get(r) == code, "%s: config-afi <%d %s>, the port is %d bits "
                          "(%d)" % (path, r, afi.get(r), w, code))
            check(ps_cfg.get("CONFIG.PSU__MAXIGP0__DATA_WIDTH") == str(w),
                  "kv260: M_AXI_HPM0_FPD is not %d bits wide" % w)
            fpd = {128: 2, 64: 1, 32: 0}[w]
            check(afi.get(14, 0) & 0x300 == fpd << 8, "%s: config-afi <14 %#x> does not select "
                  "%d bits for M_AXI_HPM0_FPD" % (path, afi.get(14, 0), w))
        else:
            for n in ("0", "1", "2"):
                check(ps_cfg.get("CONFIG.PCW_S_AXI_HP%s_DATA_WIDTH" % n) == "64",
                      "pynq_z2: S_AXI_HP%s is not 64 bits wide, the AFI's width after reset" % n)
        # The reservation in the boot device tree.
        path = os.path.join(BOARD_DIR, b, "kpa_reserved_memory.dtsi")
        dtsi = strip_comments(read(path))
        node = dts_node(dtsi, "kpa-mem")
        if check(node is not None, "%s: no kpa-mem@... node" % path):
            unit, body, cells = node
            check(dts_reg(body, cells) == [(mem_base, mem_bytes)] and unit == mem_base,
                  "%s: reserves %s, the board's device memory is %#x+%#x" % (
                      path, dts_reg(body, cells), mem_base, mem_bytes))
            check(re.search(r"\bno-map\s*;", body) is not None, "%s: kpa-mem is not no-map" %
                  path)

    # docs/board.md: the address map table.
    if len(records) == len(BOARDS):
        names = {"pynq_z2": "PYNQ-Z2", "kv260": "KV260"}
        rows = doc_table(doc, ["", "PYNQ-Z2", "KV260"])
        if check(rows is not None, "docs/board.md: no address map table (header "
                 "'| | PYNQ-Z2 | KV260 |')"):
            table = {r[0]: r[1:] for r in rows}
            for i, b in enumerate(BOARDS):
                board = records[b]["board"]
                a = kpa_reg_assignment(records[b])
                want = {
                    "registers (UIO map 0)": (num(a["offset"]), num(a["range"])),
                    "device memory (UIO map 1)": (num(board["mem_base"]),
                                                  num(board["mem_bytes"])),
                    "VDMA registers (-video vdma)": (num(board["vdma_base"]), 65536),
                }
                for label, (base, size) in want.items():
                    cell = table.get(label, [None, None])[i]
                    check(cell is not None and first_number(cell) == base and
                          size_in_cell(cell) == size,
                          "docs/board.md: '%s' of %s is %s, the Tcl says %#x, %d bytes" % (
                              label, names[b], cell, base, size))
                cell = table.get("interrupt", [None, None])[i]
                check(cell is not None and ("SPI %s" % board["irq_spi"]) in cell and
                      board["irq_name"] in cell,
                      "docs/board.md: interrupt of %s is %s, expected %s = SPI %s" % (
                          names[b], cell, board["irq_name"], board["irq_spi"]))
                cell = table.get("clock", [None, None])[i]
                check(cell is not None and ("%s MHz" % board["clock_mhz"]) in cell,
                      "docs/board.md: clock of %s is %s, the default is %s MHz" % (
                          names[b], cell, board["clock_mhz"]))
                cell = table.get("MaxLevels (default)", [None, None])[i]
                check(cell is not None and cell.startswith(board["levels"]),
                      "docs/board.md: MaxLevels of %s is %s, the default is %s" % (
                          names[b], cell, board["levels"]))
        # mem= for the PYNQ-Z2: Linux below the region, which ends DDR.
        p = records["pynq_z2"]["board"]
        m = re.search(r"\bmem=(\d+)M\b", doc)
        if check(m is not None, "docs/board.md: no mem=...M for the PYNQ-Z2"):
            check(int(m.group(1)) << 20 == num(p["mem_base"]) - num(p["ddr_base"]) and
                  num(p["mem_base"]) + num(p["mem_bytes"]) == num(p["ddr_base"]) +
                  num(p["ddr_bytes"]), "docs/board.md: mem=%sM does not stop Linux at the "
                  "PYNQ-Z2's device memory %s" % (m.group(1), p["mem_base"]))
        # The bring-up reads: register, offset, the address on each board, the value.
        rows = doc_table(doc, ["register", "offset", "PYNQ-Z2", "KV260"])
        if check(rows, "docs/board.md: no bring-up table (header "
                 "'| register | offset | PYNQ-Z2 | KV260 | reads |')"):
            for r in rows:
                name = r[0].strip("`")
                if not check(name in regs, "docs/board.md: no register %s in "
                             "rtl/kpa_regmap.json" % name):
                    continue
                check(first_number(r[1]) == regs[name], "docs/board.md: %s at offset %s, "
                      "rtl/kpa_regmap.json has %#x" % (name, r[1], regs[name]))
                for i, b in enumerate(BOARDS):
                    base = num(kpa_reg_assignment(records[b])["offset"])
                    check(first_number(r[2 + i]) == base + regs[name],
                          "docs/board.md: %s on %s at %s, expected %#x" % (
                              name, b, r[2 + i], base + regs[name]))
                # The value read: the reset value of the map, its ID and VERSION, or what
                # the wrapper's defaults and the boards' default MaxLevels synthesize.
                value = first_number(r[4])
                reset = [x["reset"] for x in rm["registers"] if x["name"] == name][0]
                if name == "ID":
                    want = int(rm["id"], 16)
                elif name == "VERSION":
                    want = int(rm["version"], 16)
                elif name == "MAX_FRAME":
                    want = (defaults["MaxHeight"] << 16) | defaults["MaxWidth"]
                elif name == "MAX_LEVELS":
                    levels = {records[b]["board"]["levels"] for b in BOARDS}
                    want = int(levels.pop()) if len(levels) == 1 else None
                elif reset.startswith("0x"):
                    want = int(reset, 16)
                else:
                    want = None
                check(want is not None and value == want, "docs/board.md: %s reads %s, "
                      "expected %s" % (name, r[4], "%#010x" % want if want is not None else
                                       "a value this check knows"))
    # kpaccel flags in the doc's command lines exist (detect's own in sw/cli/cmd_detect.cc, the
    # detection options every detecting command shares in sw/cli/detect_options.cc).
    flags = set()
    for src in ("cmd_detect.cc", "detect_options.cc"):
        flags |= set(re.findall(r'\{"([a-z-]+)",\s*"', read(os.path.join(REPO, "sw", "cli", src))))
    used = set()
    for line in doc.splitlines():
        if "kpaccel detect" in line:
            used |= set(re.findall(r"--([a-z][a-z-]*)", line.split("kpaccel detect", 1)[1]))
            lv = re.search(r"--levels (\d+)", line)
            if lv:
                check(int(lv.group(1)) <= 4, "docs/board.md: --levels %s on a default (4-level) "
                      "build" % lv.group(1))
    check(used, "docs/board.md: no kpaccel detect command line")
    used.discard("help")
    for f in sorted(used - flags):
        check(False, "docs/board.md: kpaccel detect has no --%s (sw/cli has %s)" %
              (f, ", ".join(sorted(flags))))


# ---- sources ----------------------------------------------------------------------------

def cmd_sources(args):
    cmake = [l.strip() for l in open(args.cmake_sources) if l.strip()]
    want = [f for f in cmake if not f.endswith(".vlt")]
    check(want, "%s lists no sources" % args.cmake_sources)
    accel = read(os.path.join(REPO, "rtl", "accel.cmake"))
    top = read(os.path.join(REPO, "rtl", "kpa_accel.sv"))
    wrapper = read(os.path.join(BOARD_DIR, "common", "kpa_accel_bd.v"))
    top_params = set(re.findall(r"parameter\s+(Pattern\w+)\s*=", top))
    wrapper_params = set(re.findall(r"parameter\s+(Pattern\w+)\s*=", wrapper))
    check(top_params and top_params == wrapper_params, "kpa_accel's Pattern parameters %s, "
          "kpa_accel_bd's %s" % (sorted(top_params), sorted(wrapper_params)))
    # The memh files rtl/accel.cmake gives the Verilator model, by parameter.
    model_files = dict(re.findall(r"-G(Pattern\w+)=\\\"\$\{KPA_RTL_GENERATED_DIR\}/(\w+\.memh)",
                                  accel))
    check(set(model_files) == top_params, "rtl/accel.cmake passes %s to the model; kpa_accel has "
          "%s" % (sorted(model_files), sorted(top_params)))
    for b in BOARDS:
        args.board_name = b
        rec, _ = run_stub(args, args.tclsh, args.work, "sources-" + b, [])
        if rec is None:
            continue
        got = [f["path"] for f in rec["files"]
               if f["fileset"] == "sources_1" and f["path"].endswith(".sv")]
        if got != want:
            missing = [f for f in want if f not in got]
            extra = [f for f in got if f not in want]
            msg = "%s: the Tcl's SystemVerilog sources differ from KPA_RTL_ACCEL_SOURCES " \
                  "(rtl/accel.cmake) less the .vlt files" % b
            if missing:
                msg += "\n  missing from board/common/kpa_sources.tcl: " + ", ".join(missing)
            if extra:
                msg += "\n  not in KPA_RTL_ACCEL_SOURCES: " + ", ".join(extra)
            if not missing and not extra:
                msg += "\n  order: Tcl %s\n  CMake %s" % (
                    [os.path.basename(f) for f in got], [os.path.basename(f) for f in want])
            check(False, msg)
        for f in rec["files"]:
            if f["path"].endswith(".sv"):
                check(f["type"] == "SystemVerilog", "%s: %s is not SystemVerilog" % (
                    b, f["path"]))
        cfg = rec["cells"]["kpa"]["config"]
        given = {k[len("CONFIG."):]: os.path.basename(v) for k, v in cfg.items()
                 if k.startswith("CONFIG.Pattern")}
        check(given == model_files, "%s: the kpa cell's pattern files %s, rtl/accel.cmake's %s"
              % (b, given, model_files))
        memh = sorted(os.path.basename(f["path"]) for f in rec["files"]
                      if f["path"].endswith(".memh"))
        check(memh == sorted(model_files.values()), "%s: adds pattern files %s, expected %s" % (
            b, memh, sorted(model_files.values())))


# ---- dtc --------------------------------------------------------------------------------

BASES = {
    # A base tree with the labels each overlay refers to, as the boards' device trees have.
    "pynq_z2": """/dts-v1/;
/ {
	#address-cells = <1>;
	#size-cells = <1>;
	fpga_full: fpga-full { compatible = "fpga-region"; #address-cells = <1>; #size-cells = <1>; ranges; };
	amba: axi {
		compatible = "simple-bus"; #address-cells = <1>; #size-cells = <1>; ranges;
		intc: interrupt-controller@f8f01000 { compatible = "arm,cortex-a9-gic"; #interrupt-cells = <3>; interrupt-controller; reg = <0xf8f01000 0x1000>, <0xf8f00100 0x100>; };
		clkc: clkc@100 { compatible = "xlnx,ps7-clkc"; #clock-cells = <1>; reg = <0x100 0x100>; };
	};
};
""",
    "kv260": """/dts-v1/;
/ {
	#address-cells = <2>;
	#size-cells = <2>;
	fpga_full: fpga-full { compatible = "fpga-region"; #address-cells = <2>; #size-cells = <2>; ranges; };
	zynqmp_clk: clock-controller { compatible = "xlnx,zynqmp-clk"; #clock-cells = <1>; };
	zynqmp_reset: reset-controller { compatible = "xlnx,zynqmp-reset"; #reset-cells = <1>; };
	amba: axi {
		compatible = "simple-bus"; #address-cells = <2>; #size-cells = <2>; ranges;
		gic: interrupt-controller@f9010000 { compatible = "arm,gic-400"; #interrupt-cells = <3>; interrupt-controller; reg = <0x0 0xf9010000 0x0 0x10000>, <0x0 0xf9020000 0x0 0x20000>; };
	};
};
""",
}


def tool(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    check(p.returncode == 0, "%s failed:\n%s" % (" ".join(cmd), p.stdout))
    return p.returncode == 0, p.stdout


def cells_of(out):
    return [int(x, 0) for x in out.split()]


def cmd_dtc(args):
    for b in BOARDS:
        args.board_name = b
        rec, _ = run_stub(args, args.tclsh, args.work, "dtc-" + b, [])
        if rec is None:
            continue
        board = rec["board"]
        a = kpa_reg_assignment(rec)
        wide = b == "kv260"
        def split(v):
            return [v >> 32, v & 0xFFFFFFFF] if wide else [v]
        want = split(num(a["offset"])) + split(num(a["range"])) + \
            split(num(board["mem_base"])) + split(num(board["mem_bytes"]))
        base_dts = os.path.join(args.work, "base-%s.dts" % b)
        with open(base_dts, "w") as f:
            f.write(BASES[b])
        base = os.path.join(args.work, "base-%s.dtb" % b)
        dtbo = os.path.join(args.work, "kpa_%s.dtbo" % b)
        merged = os.path.join(args.work, "merged-%s.dtb" % b)
        ok, _ = tool([args.dtc, "-q", "-@", "-I", "dts", "-O", "dtb", "-o", base, base_dts])
        ok2, out = tool([args.dtc, "-@", "-I", "dts", "-O", "dtb", "-o", dtbo,
                         os.path.join(BOARD_DIR, b, "kpa_%s.dtso" % b)])
        check(not out.strip(), "%s: dtc warns about kpa_%s.dtso:\n%s" % (b, b, out))
        if not (ok and ok2):
            continue
        ok, _ = tool([args.fdtoverlay, "-i", base, "-o", merged, dtbo])
        if not ok:
            continue
        node = "/axi/kpa-accel@%x" % num(a["offset"])
        ok, out = tool([args.fdtget, "-t", "x", merged, node, "reg"])
        if ok:
            check(cells_of("0x" + out.replace(" ", " 0x")) == want,
                  "%s: the applied overlay's %s reg is %s, the Tcl map gives %s" % (
                      b, node, out.strip(), " ".join("%x" % v for v in want)))
        ok, out = tool([args.fdtget, "-t", "s", merged, node, "compatible"])
        check(out.strip() == "generic-uio", "%s: %s compatible %s" % (b, node, out.strip()))
        ok, out = tool([args.fdtget, "-t", "s", merged, "/fpga-full", "firmware-name"])
        check(out.strip() == "kpa_%s.bit.bin" % b, "%s: firmware-name %s" % (b, out.strip()))
        # The reservation compiles in a root of the board's cells and reads back.
        root = os.path.join(args.work, "reserved-%s.dts" % b)
        cells = 2 if wide else 1
        with open(root, "w") as f:
            f.write('/dts-v1/;\n/ { #address-cells = <%d>; #size-cells = <%d>; };\n'
                    '/include/ "%s"\n' % (cells, cells,
                                          os.path.join(BOARD_DIR, b, "kpa_reserved_memory.dtsi")))
        dtb = os.path.join(args.work, "reserved-%s.dtb" % b)
        ok, out = tool([args.dtc, "-I", "dts", "-O", "dtb", "-o", dtb, root])
        check(not out.strip(), "%s: dtc warns about kpa_reserved_memory.dtsi:\n%s" % (b, out))
        if ok:
            node = "/reserved-memory/kpa-mem@%x" % num(board["mem_base"])
            ok, out = tool([args.fdtget, "-t", "x", dtb, node, "reg"])
            if ok:
                want = split(num(board["mem_base"])) + split(num(board["mem_bytes"]))
                check(cells_of("0x" + out.replace(" ", " 0x")) == want,
                      "%s: %s reg %s, the board's device memory %s" % (
                          b, node, out.strip(), " ".join("%x" % v for v in want)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=("tcl", "regmap", "sources", "dtc"))
    ap.add_argument("--board", choices=BOARDS)
    ap.add_argument("--tclsh", default="tclsh")
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--cmake-sources")
    ap.add_argument("--dtc", default="dtc")
    ap.add_argument("--fdtoverlay", default="fdtoverlay")
    ap.add_argument("--fdtget", default="fdtget")
    args = ap.parse_args()
    args.build_dir = os.path.abspath(args.build_dir)
    os.makedirs(args.work, exist_ok=True)
    if args.what == "tcl":
        if not args.board:
            ap.error("tcl needs --board")
        args.board_name = args.board
        cmd_tcl(args)
    elif args.what == "regmap":
        cmd_regmap(args)
    elif args.what == "sources":
        if not args.cmake_sources:
            ap.error("sources needs --cmake-sources")
        cmd_sources(args)
    else:
        cmd_dtc(args)
    for e in errors:
        sys.stderr.write("check_board.py %s: %s\n" % (args.what, e))
    if not errors:
        print("check_board.py %s: all checks hold" % args.what)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
