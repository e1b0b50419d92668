// kpa_describe_pattern: the rotated-BRIEF pattern table (ROM) that the describe engines share,
// one read port an engine.
//
// Line b * 256 + t (the address) holds test t of angle bin b of the 64-bin table, point 2t in
// bits 15:0 and point 2t+1 in bits 31:16, each XXYY = signed int8 x, y (the generated file,
// hls/tools/kpa_gen_tables). A read port gives the line of the address of the cycle before
// (read latency 1: the block RAM's output, which kpa_describe_brief registers once more).
//
// One table for the two engines: a block RAM has two ports, and each engine reads one test (two
// points) a clock, so the two ports of one 16,384 x 32 ROM serve both. With a table an engine
// the whole top took 155 RAMB36 on the Zynq-7020 (140 with this one) and 312 DP16KD on the
// ECP5 (283); docs/results/fpga-accel.md, docs/rtl.md.
//
// 32 bins use the even bins of the 64-bin table: bin b of 32 stands for the same angle
// (b * 11.25 degrees) as bin 2b of 64, and the generated tables agree (hls_stage_test
// Tables.ThirtyTwoBinPatternIsTheEvenBinsOfTheSixtyFourBinPattern); the simulation reads
// PatternFile32 and stops if it differs from the even bins of PatternFile64.
module kpa_describe_pattern #(
  parameter PatternFile64 = "kpa_pattern64.memh",  // untyped: Yosys reads no string type
  parameter PatternFile32 = "kpa_pattern32.memh"
) (
  input  logic        clk_i,
  input  logic [13:0] addr_a_i,  // {bin of 64, test}
  output logic [31:0] data_a_o,
  input  logic [13:0] addr_b_i,
  output logic [31:0] data_b_o
);

  logic [31:0] pattern_q [64 * 256];

  initial begin
`ifndef SYNTHESIS
    // $readmemh only warns about a missing file; a missing table is an error.
    begin : check_files
      int fd64, fd32;
      fd64 = $fopen(PatternFile64, "r");
      fd32 = $fopen(PatternFile32, "r");
      if (fd64 == 0 || fd32 == 0)
        $fatal(1, "pattern table %s or %s not found", PatternFile64, PatternFile32);
      $fclose(fd64);
      $fclose(fd32);
    end
`endif
    $readmemh(PatternFile64, pattern_q);
`ifndef SYNTHESIS
    begin : check32
      logic [31:0] pattern32 [32 * 256];
      $readmemh(PatternFile32, pattern32);
      for (int b = 0; b < 32; b++) begin
        for (int t = 0; t < 256; t++) begin
          if (pattern32[b * 256 + t] != pattern_q[2 * b * 256 + t])
            $fatal(1, "%s bin %0d test %0d is not bin %0d of %s", PatternFile32, b, t, 2 * b,
                   PatternFile64);
        end
      end
    end
`endif
  end

  always_ff @(posedge clk_i) begin
    data_a_o <= pattern_q[addr_a_i];
    data_b_o <= pattern_q[addr_b_i];
  end

endmodule
