# The sources of the kpa_accel top that a board project adds, in the order of
# KPA_RTL_ACCEL_SOURCES (rtl/accel.cmake, with rtl/CMakeLists.txt's KPA_RTL_SOURCES inside it)
# less Verilator's waiver files (.vlt): the generated packages first, then rtl/. The CTest
# board_sources (board/test/check_board.py sources) fails when this list and the CMake one
# differ, so a source added to or removed from rtl/accel.cmake must be added or removed here.
#
# The generated files are made by the build's configure step (`make`, or
# `cmake -S . -B build -G Ninja`) into build/generated-rtl/: the two packages from
# rtl/kpa_regmap.json and the table generator, and the pattern tables that kpa_accel's
# Pattern* parameters name (kpa_accel_model in rtl/accel.cmake passes the same three).

namespace eval kpa {
  # In <build>/generated-rtl/.
  variable generated_sources {
    kpa_tables_pkg.sv
    kpa_regmap_pkg.sv
  }
  # In rtl/.
  variable rtl_sources {
    kpa_ram.sv
    kpa_mul.sv
    kpa_spill.sv
    kpa_fifo.sv
    kpa_raster_pos.sv
    kpa_video_in.sv
    kpa_resize_dda.sv
    kpa_downscale.sv
    kpa_fast_score.sv
    kpa_fast.sv
    kpa_select.sv
    kpa_detect.sv
    kpa_blur.sv
    kpa_describe_bin.sv
    kpa_describe_blur.sv
    kpa_describe_brief.sv
    kpa_describe_fetch.sv
    kpa_describe_pattern.sv
    kpa_describe.sv
    kpa_mem_writer_packer.sv
    kpa_mem_writer_burst.sv
    kpa_accel_rd_split.sv
    kpa_mem_writer.sv
    kpa_frame_reader.sv
    kpa_ram_fifo.sv
    kpa_regs.sv
    kpa_accel.sv
  }
  # In <build>/generated-rtl/: kpa_accel's parameter -> its file.
  variable pattern_files {
    PatternFileQuarter kpa_pattern_quarter.memh
    PatternFile64      kpa_pattern64.memh
    PatternFile32      kpa_pattern32.memh
  }
  # In board/common/: the module-reference tops.
  variable board_sources {
    kpa_accel_bd.v
    kpa_tpg.v
  }
}

# The SystemVerilog sources as absolute paths, in compile order.
proc kpa::accel_sources {repo build_dir} {
  set out {}
  foreach f $kpa::generated_sources {
    lappend out [file join $build_dir generated-rtl $f]
  }
  foreach f $kpa::rtl_sources {
    lappend out [file join $repo rtl $f]
  }
  return $out
}

# The pattern tables: a dict of kpa_accel parameter -> absolute path.
proc kpa::pattern_paths {build_dir} {
  set out [dict create]
  dict for {param f} $kpa::pattern_files {
    dict set out $param [file join $build_dir generated-rtl $f]
  }
  return $out
}
