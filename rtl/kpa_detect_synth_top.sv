// kpa_detect_synth_top: kpa_detect as scripts/fpga-report synthesizes it.
//
// The run-time ports of kpa_detect (sizes, levels, threshold, features, capacity: 329 bits)
// are loaded through a byte-wide shift register here, standing in for the AXI4-Lite register
// file, so that the design fits the pins of a real package; the observation outputs are left
// unused and are removed by synthesis. The figures of docs/results/fpga.md are this top's, at
// the default parameters; `scripts/fpga-report --quick` sets smaller ones. Not used in
// simulation.
module kpa_detect_synth_top #(
  parameter int unsigned MaxWidth  = 1920,
  parameter int unsigned MaxHeight = 1080,
  parameter int unsigned MaxLevels = 8,
  parameter int unsigned CandDepth = 4096,
  localparam int unsigned CoordWidth = 11,
  localparam int unsigned CountWidth = $clog2(CandDepth + 1),
  localparam int unsigned CfgBits = 4 + 8 + 2 * MaxLevels * CoordWidth + MaxLevels * 16 +
                                    CountWidth,
  localparam int unsigned CfgBytes = (CfgBits + 7) / 8
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        s_axis_tvalid_i,
  output logic        s_axis_tready_o,
  input  logic [7:0]  s_axis_tdata_i,
  input  logic        s_axis_tuser_i,
  input  logic        s_axis_tlast_i,
  output logic        m_axis_tvalid_o,
  input  logic        m_axis_tready_i,
  output logic [63:0] m_axis_tdata_o,
  output logic        m_axis_tlast_o,
  input  logic        cfg_valid_i,      // shift cfg_byte_i into the configuration
  input  logic [7:0]  cfg_byte_i,
  input  logic        err_clear_i,
  output logic        idle_o,
  output logic        done_o,
  output logic [3:0]  err_o,
  output logic        overflow_o
);

  logic [8*CfgBytes-1:0] cfg_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) cfg_q <= '0;
    else if (cfg_valid_i) cfg_q <= {cfg_q[8*CfgBytes-9:0], cfg_byte_i};
  end

  logic [3:0]                      levels;
  logic [7:0]                      threshold;
  logic [MaxLevels*CoordWidth-1:0] level_width, level_height;
  logic [MaxLevels*16-1:0]         features;
  logic [CountWidth-1:0]           capacity;

  // The configuration and the stream each come through one more register, as in the whole
  // top they come from the register file and a stream source, not from pins: no pin's first
  // flip-flop is then in series with logic of kpa_detect (the pins sit wherever the placer
  // puts them).
  logic [CfgBits-1:0] cfg2_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) cfg2_q <= '0;
    else cfg2_q <= cfg_q[CfgBits-1:0];
  end

  assign {levels, threshold, level_width, level_height, features, capacity} = cfg2_q;

  logic       in_valid, in_ready, in_user, in_last;
  logic [7:0] in_data;
  kpa_spill #(.Width(10)) u_in_slice (
    .clk_i,
    .rst_ni,
    .in_valid_i (s_axis_tvalid_i),
    .in_ready_o (s_axis_tready_o),
    .in_data_i  ({s_axis_tuser_i, s_axis_tlast_i, s_axis_tdata_i}),
    .out_valid_o(in_valid),
    .out_ready_i(in_ready),
    .out_data_o ({in_user, in_last, in_data})
  );

  logic [MaxLevels-1:0]            overflow;
  logic [31:0]                     drop_count, cand_dropped, kept_count;
  logic [MaxLevels*32-1:0]         cand_count;
  logic [MaxLevels*CountWidth-1:0] cand_stored;
  logic [MaxLevels*9-1:0]          cutoff;
  logic [2:0]                      out_fifo_max;
  logic [MaxLevels*5-1:0]          share_max;
  logic                            frame_start;
  logic [MaxLevels-1:0]            lvl_valid, cand_valid;
  logic [MaxLevels*8-1:0]          lvl_pix;
  logic [MaxLevels*30-1:0]         cand_data;

  kpa_detect #(
    .MaxWidth (MaxWidth),
    .MaxHeight(MaxHeight),
    .MaxLevels(MaxLevels),
    .CandDepth(CandDepth)
  ) u_detect (
    .clk_i,
    .rst_ni,
    .s_axis_tvalid_i(in_valid),
    .s_axis_tready_o(in_ready),
    .s_axis_tdata_i (in_data),
    .s_axis_tuser_i (in_user),
    .s_axis_tlast_i (in_last),
    .m_axis_tvalid_o,
    .m_axis_tready_i,
    .m_axis_tdata_o,
    .m_axis_tlast_o,
    .levels_i      (levels),
    .threshold_i   (threshold),
    .level_width_i (level_width),
    .level_height_i(level_height),
    .features_i    (features),
    .capacity_i    (capacity),
    .err_clear_i,
    .idle_o,
    .done_o,
    .err_o,
    .drop_count_o  (drop_count),
    .overflow_o    (overflow),
    .cand_dropped_o(cand_dropped),
    .cand_count_o  (cand_count),
    .cand_stored_o (cand_stored),
    .kept_count_o  (kept_count),
    .cutoff_o      (cutoff),
    .out_fifo_max_o(out_fifo_max),
    .share_max_o   (share_max),
    .frame_start_o (frame_start),
    .lvl_valid_o   (lvl_valid),
    .lvl_pix_o     (lvl_pix),
    .cand_valid_o  (cand_valid),
    .cand_data_o   (cand_data)
  );

  assign overflow_o = |overflow;

  // Status and observation outputs that the register file would read; unused here.
  logic unused_status;
  assign unused_status = ^{drop_count, cand_dropped, kept_count, cand_count, cand_stored,
                           cutoff, out_fifo_max, share_max, frame_start, lvl_valid, lvl_pix, cand_valid,
                           cand_data, cfg_q[8*CfgBytes-1:CfgBits]};

endmodule
