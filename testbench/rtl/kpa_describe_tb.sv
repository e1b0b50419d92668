// kpa_describe_tb: the describe engine with the pattern table it reads (kpa_describe_pattern's
// port A; port B, the other engine's in kpa_accel, reads bin 63 test 255 here), the ports those
// of kpa_describe. The top of rtl_describe_test's model (testbench/rtl/describe.cmake).
module kpa_describe_tb #(
  parameter PatternFileQuarter = "kpa_pattern_quarter.memh",
  parameter PatternFile64 = "kpa_pattern64.memh",
  parameter PatternFile32 = "kpa_pattern32.memh"
) (
  input  logic         clk_i,
  input  logic         rst_ni,
  input  logic         job_valid_i,
  output logic         job_ready_o,
  input  logic [10:0]  job_x_i,
  input  logic [10:0]  job_y_i,
  input  logic [3:0]   job_level_i,
  input  logic [7:0]   job_score_i,
  input  logic         job_bins64_i,
  input  logic [10:0]  job_stride_i,
  input  logic [63:0]  job_image_addr_i,
  output logic         rd_req_valid_o,
  input  logic         rd_req_ready_i,
  output logic [63:0]  rd_req_addr_o,
  output logic [3:0]   rd_req_beats_o,
  input  logic         rd_data_valid_i,
  output logic         rd_data_ready_o,
  input  logic [63:0]  rd_data_i,
  output logic         rec_valid_o,
  input  logic         rec_ready_i,
  output logic [383:0] rec_data_o
);

  logic [13:0] pat_addr;
  logic [31:0] pat_data;
  logic [31:0] pat_data_b_unused;

  kpa_describe_pattern #(
    .PatternFileQuarter(PatternFileQuarter), .PatternFile64(PatternFile64),
    .PatternFile32(PatternFile32)
  ) u_pattern (
    .clk_i,
    .addr_a_i(pat_addr),
    .data_a_o(pat_data),
    .addr_b_i('1),
    .data_b_o(pat_data_b_unused)
  );

  // Every port of kpa_describe but the table's is a port of this module, by the same name.
  kpa_describe u_describe (
    .*,
    .pat_addr_o(pat_addr),
    .pat_data_i(pat_data)
  );

endmodule
