// kpa_accel: the top of the keypoint accelerator, the RTL twin of hls/kpa_top.cc.
//
// AXI4-Lite registers (kpa_regs, docs/register-map.md), AXI4-Stream video in, an AXI4 memory
// master m_axi (64-bit, INCR bursts, no IDs) shared by the frame reader, the image writers,
// describe engine 0's reads and the record writer, a read-only AXI4 master m_axi1 of the same
// form for describe engine 1's reads, and an interrupt line.
//
// A frame, from the accepted AP_START (the configuration registers are taken then):
//   Check   RegsValid of hls/kpa_top.cc (each LEVEL_WIDTH[k] at most level_max(MaxWidth, k),
//           hls::LevelMaxWidth), LEVELS at most MaxLevels (a build may have fewer level units
//           than the design's 8: MAX_LEVELS says how many, and the per-level registers of the
//           others read 0, kpa_regs), the frame within MaxWidth x MaxHeight, OUT_ADDR 8-aligned and
//           CAND_ADDR 4-aligned (as the register model), then the level offsets
//           (sum of the areas of the levels below, one multiplier, three cycles a level),
//           each level at most 5/6 of the one before plus 2 pixels (6 w_k <= 5 w_(k-1) + 12,
//           the same for heights: the rates the shared FAST score units are sized for) and
//           LEVEL_BYTES >= their sum. Refused: STATUS.BAD_REGS, done, nothing read or written.
//   Pass 1  the frame streams into kpa_detect, from the AXI4-Stream input (INPUT.FROM_MEMORY
//           = 0; s_axis_tready is low outside this pass) or from memory (kpa_frame_reader).
//           Each level's pixel stream is written to LEVEL_ADDR + offset_k + y*w_k + x by
//           kpa_mem_writer (only the level images: the describe engines blur the window of
//           each keypoint themselves, in pass 2). Candidates stay on
//           chip in kpa_detect (capacity min(CAND_CAPACITY, CandDepth)); CAND_ADDR is not
//           used. The pass ends when every enabled stream is complete and every image write
//           has its B response. kpa_detect's kept records go into the kept queue (a block-RAM
//           FIFO) as its emitter produces them, and an end mark closes the frame's.
//   Pass 2  from the hand-over (below): the kept records become jobs of two kpa_describe
//           engines, in turn (image base of the level, stride w_k, bins); engine 0's
//           reads go out on m_axi's AR/R, engine 1's on m_axi1's (split at 4 KiB pages);
//           their records are taken in turn, so record i is the kept queue's i-th; it goes to
//           OUT_ADDR + 16 + 48 i (6-beat bursts, split at a 4 KiB page) while
//           i < OUT_CAPACITY, else OUT_DROPPED counts it and STATUS.OUT_OVERFLOW is set.
//   Header  after the end mark and the last record's B response, the 16-byte header at
//           OUT_ADDR (hls::PackHeader: OUT_COUNT, OUT_DROPPED, the STATUS flags, the magic
//           "KPA1"); done after its B response. A refused frame has none.
// Two engines run these: pass 1 (check, pass 1) and pass 2 (pass 2, header, done). A frame
// goes from the first to the second when the second is free, with its configuration and, once
// kpa_detect has emitted it, its pass-1 status; the first then takes the next start. So the
// next frame's detection runs during this frame's description, unless it must wait for this
// frame's done: a frame from memory (the frame reader and describe engine 0 share AR/R), or
// one whose level_mem meets this frame's level_mem or out_mem (always so
// with AUTO_RESTART, which keeps the buffers). Frames finish in the order of their starts.
// A malformed input frame is aborted by kpa_detect (err_o): the top waits for it to recover,
// flushes what the writers hold, and finishes the frame with done, STATUS.BAD_STREAM and no
// records. STREAM_ERRORS = the beats kpa_detect took outside a frame while this frame ran
// (before its start of frame, and between the abort and the closing of the input) + one for
// each malformation kpa_detect reported (short line, long line, start of frame inside the
// frame; at most one a frame, as it aborts). hls counts every beat whose tuser/tlast is wrong
// and still describes the frame. A level that did not receive its programmed size (err_o[3],
// a guard against a design fault: the taps come from the programmed sizes, so accepted sizes
// off ORB's pyramid run as C-sim runs them) is also aborted and reported as BAD_REGS (then,
// unlike a refusal, the frame was read and level images were written).
//
// Status (taken at done, held until the next frame's done): STATUS flags as hls::kFlag*,
// OUT_COUNT, OUT_DROPPED, STREAM_ERRORS, CYCLES (cycles after the accepted start up to done),
// CAND_COUNT[k] (kpa_detect's candidate observation stream: after the border drop, stored or
// not), CAND_DROPPED[k] (those minus the stored count), CUTOFF[k], KEPT[k] (records of level
// k on the kept stream, written or dropped); levels >= LEVELS read 0. STATUS.BUS_ERROR (no hls::kFlag: C-sim has no bus): a
// B or R response other than OKAY during the frame, or a write the memory writer lost (while
// two frames are in flight, both report it).
module kpa_accel #(
  parameter int unsigned MaxWidth  = 1920,
  parameter int unsigned MaxHeight = 1080,
  parameter int unsigned MaxLevels = 8,
  parameter int unsigned CandDepth = 4096,
  parameter int unsigned KeptDepth = 4096,  // the kept queue: records between the two passes
  parameter PatternFileQuarter = "kpa_pattern_quarter.memh",  // untyped, as kpa_describe_pattern
  parameter PatternFile64 = "kpa_pattern64.memh",  // simulation checks only
  parameter PatternFile32 = "kpa_pattern32.memh"
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  // AXI4-Lite slave, registers (10-bit byte address, 32-bit data).
  input  logic        s_axil_awvalid_i, output logic s_axil_awready_o, input logic [9:0] s_axil_awaddr_i,
  input  logic        s_axil_wvalid_i,  output logic s_axil_wready_o,  input logic [31:0] s_axil_wdata_i,
  input  logic [3:0]  s_axil_wstrb_i,
  output logic        s_axil_bvalid_o,  input  logic s_axil_bready_i,  output logic [1:0] s_axil_bresp_o,
  input  logic        s_axil_arvalid_i, output logic s_axil_arready_o, input logic [9:0] s_axil_araddr_i,
  output logic        s_axil_rvalid_o,  input  logic s_axil_rready_i,  output logic [31:0] s_axil_rdata_o,
  output logic [1:0]  s_axil_rresp_o,
  // AXI4-Stream video in.
  input  logic        s_axis_tvalid_i, output logic s_axis_tready_o, input logic [7:0] s_axis_tdata_i,
  input  logic        s_axis_tuser_i,  input  logic s_axis_tlast_i,
  // AXI4 memory master: 64-bit address, 64-bit data, INCR bursts, no IDs (responses in order).
  output logic        m_axi_awvalid_o, input logic m_axi_awready_i, output logic [63:0] m_axi_awaddr_o,
  output logic [7:0]  m_axi_awlen_o,   output logic [2:0] m_axi_awsize_o, output logic [1:0] m_axi_awburst_o,
  output logic        m_axi_wvalid_o,  input logic m_axi_wready_i,  output logic [63:0] m_axi_wdata_o,
  output logic [7:0]  m_axi_wstrb_o,   output logic m_axi_wlast_o,
  input  logic        m_axi_bvalid_i,  output logic m_axi_bready_o, input logic [1:0] m_axi_bresp_i,
  output logic        m_axi_arvalid_o, input logic m_axi_arready_i, output logic [63:0] m_axi_araddr_o,
  output logic [7:0]  m_axi_arlen_o,   output logic [2:0] m_axi_arsize_o, output logic [1:0] m_axi_arburst_o,
  input  logic        m_axi_rvalid_i,  output logic m_axi_rready_o, input logic [63:0] m_axi_rdata_i,
  input  logic [1:0]  m_axi_rresp_i,   input logic m_axi_rlast_i,
  // AXI4 read-only master of describe engine 1: as m_axi's AR and R.
  output logic        m_axi1_arvalid_o, input logic m_axi1_arready_i, output logic [63:0] m_axi1_araddr_o,
  output logic [7:0]  m_axi1_arlen_o,   output logic [2:0] m_axi1_arsize_o, output logic [1:0] m_axi1_arburst_o,
  input  logic        m_axi1_rvalid_i,  output logic m_axi1_rready_o, input logic [63:0] m_axi1_rdata_i,
  input  logic [1:0]  m_axi1_rresp_i,   input logic m_axi1_rlast_i,
  output logic        interrupt_o
);

  localparam int unsigned CoordWidth = 11;
  localparam int unsigned CountWidth = $clog2(CandDepth + 1);
  localparam int unsigned RecWidth   = 2 * CoordWidth + 8;
  localparam int unsigned NumStreams = MaxLevels;      // level k: stream k
  // The bits that index a per-level array (levels are 3 bits wide, 0..MaxLevels-1 in use).
  localparam int unsigned LvlBits    = (MaxLevels > 1) ? $clog2(MaxLevels) : 1;
  localparam int unsigned MinSize    = 32;             // kpa::kMinWidth, kpa::kMinHeight
  localparam int unsigned FastWindow = 7;              // kpa::kFastWindow
  // An aborted frame: cycles from kpa_detect's idle to the flush of the writer's byte ports,
  // for the pixels still in the registers between kpa_detect's level streams and the writer.
  localparam int unsigned DrainCycles = 63;
  localparam int unsigned HeaderWords = 2;             // hls::kHeaderWords
  // A level stream's byte offset in its buffer (LEVEL_ADDR), plus the
  // buffer's address modulo 8: below the area of MaxLevels full frames (the levels shrink) + 8.
  localparam int unsigned OffWidth   = $clog2(MaxLevels * MaxWidth * MaxHeight + 8);

  // Largest size of level k, as kpa_detect sizes its level units.
  function automatic int unsigned level_max(int unsigned extent, int unsigned k);
    longint unsigned num, den;
    num = longint'(extent);
    den = 1;
    for (int unsigned i = 0; i < k; i++) begin
      num = num * 5;
      den = den * 6;
    end
    level_max = int'(num / den) + 2;
  endfunction

  // ------------------------------------------------------------------------------------------
  // Register file.
  // ------------------------------------------------------------------------------------------
  logic                    core_idle, core_ready, start, done;
  logic [31:0]             r_width, r_height, r_levels, r_threshold, r_bins, r_input;
  logic [MaxLevels*32-1:0] r_lw, r_lh, r_lf;
  logic [63:0]             r_frame_addr, r_level_addr, r_cand_addr, r_out_addr;
  logic [31:0]             r_level_bytes, r_cand_capacity, r_out_capacity;
  logic [31:0]             st_flags_q, st_out_count_q, st_out_dropped_q, st_stream_err_q;
  logic [63:0]             st_cycles_q;
  logic [MaxLevels*32-1:0] st_cand_count, st_cand_dropped, st_cutoff, st_kept;
  logic [31:0]             st_cand_count_q [MaxLevels];
  logic [31:0]             st_cand_dropped_q [MaxLevels];
  logic [8:0]              st_cutoff_q [MaxLevels];
  logic [31:0]             st_kept_q [MaxLevels];

  kpa_regs #(.MaxWidth(MaxWidth), .MaxHeight(MaxHeight), .MaxLevels(MaxLevels)) u_regs (
    .clk_i,
    .rst_ni,
    .awvalid_i       (s_axil_awvalid_i),
    .awready_o       (s_axil_awready_o),
    .awaddr_i        (s_axil_awaddr_i),
    .wvalid_i        (s_axil_wvalid_i),
    .wready_o        (s_axil_wready_o),
    .wdata_i         (s_axil_wdata_i),
    .wstrb_i         (s_axil_wstrb_i),
    .bvalid_o        (s_axil_bvalid_o),
    .bready_i        (s_axil_bready_i),
    .bresp_o         (s_axil_bresp_o),
    .arvalid_i       (s_axil_arvalid_i),
    .arready_o       (s_axil_arready_o),
    .araddr_i        (s_axil_araddr_i),
    .rvalid_o        (s_axil_rvalid_o),
    .rready_i        (s_axil_rready_i),
    .rdata_o         (s_axil_rdata_o),
    .rresp_o         (s_axil_rresp_o),
    .interrupt_o,
    .core_idle_i     (core_idle),
    .core_ready_i    (core_ready),
    .start_o         (start),
    .done_i          (done),
    .width_o         (r_width),
    .height_o        (r_height),
    .levels_o        (r_levels),
    .threshold_o     (r_threshold),
    .bins_o          (r_bins),
    .input_o         (r_input),
    .level_width_o   (r_lw),
    .level_height_o  (r_lh),
    .level_features_o(r_lf),
    .frame_addr_o    (r_frame_addr),
    .level_addr_o    (r_level_addr),
    .cand_addr_o     (r_cand_addr),
    .out_addr_o      (r_out_addr),
    .level_bytes_o   (r_level_bytes),
    .cand_capacity_o (r_cand_capacity),
    .out_capacity_o  (r_out_capacity),
    .status_i        (st_flags_q),
    .out_count_i     (st_out_count_q),
    .out_dropped_i   (st_out_dropped_q),
    .stream_errors_i (st_stream_err_q),
    .cycles_i        (st_cycles_q),
    .cand_count_i    (st_cand_count),
    .cand_dropped_i  (st_cand_dropped),
    .cutoff_i        (st_cutoff),
    .kept_i          (st_kept)
  );

  // ------------------------------------------------------------------------------------------
  // The configuration of the frame, taken at the accepted start.
  // ------------------------------------------------------------------------------------------
  logic [31:0] c_width_q, c_height_q, c_levels_q, c_level_bytes_q, c_cand_cap_q, c_out_cap_q;
  logic [7:0]  c_threshold_q, c_bins_q;
  logic        c_from_mem_q;
  logic [15:0] c_lw_q [MaxLevels];
  logic [15:0] c_lh_q [MaxLevels];
  logic [15:0] c_lf_q [MaxLevels];
  logic [63:0] c_frame_addr_q, c_level_addr_q, c_out_addr_q;
  logic [1:0]  c_cand_align_q;

  // What kpa_detect and the units see (stable while a frame runs).
  logic [3:0]                      d_levels;
  logic [MaxLevels*CoordWidth-1:0] d_lw, d_lh;
  logic [MaxLevels*16-1:0]         d_lf;
  logic [CountWidth-1:0]           d_capacity;
  logic [MaxLevels-1:0]            lvl_on_q;  // level k is in the frame (k < LEVELS)
  logic [MaxLevels-1:0]            lw_fits;  // LEVEL_WIDTH[k] within level k's line buffers

  assign d_levels   = c_levels_q[3:0];
  assign d_capacity = (c_cand_cap_q > 32'(CandDepth)) ? CountWidth'(CandDepth)
                                                      : CountWidth'(c_cand_cap_q);
  for (genvar k = 0; k < MaxLevels; k++) begin : g_cfg
    assign d_lw[CoordWidth*k +: CoordWidth] = c_lw_q[k][CoordWidth-1:0];
    assign d_lh[CoordWidth*k +: CoordWidth] = c_lh_q[k][CoordWidth-1:0];
    assign d_lf[16*k +: 16]                 = c_lf_q[k];
    assign lw_fits[k]                       = (32'(c_lw_q[k]) <= level_max(MaxWidth, k));
  end
  // A register, so that LEVELS's 32-bit comparisons do not lie between the configuration and
  // the writer's FIFOs (through the streams' flush). LEVELS is taken on the start, StCheck comes
  // next, and nothing reads lvl_on_q before StArea (asserted, a_lvl_on).
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) lvl_on_q <= '0;
    else
      for (int k = 0; k < MaxLevels; k++) lvl_on_q[k] <= (32'(k) < c_levels_q);
  end

  // hls::RegsValid and the frame limits, on the taken configuration (registered in StCheck;
  // the level chain's rates are checked in the area loop, chain_ok_q).
  logic regs_ok;
  always_comb begin
    regs_ok = (c_width_q >= 32'(MinSize)) && (c_width_q <= 32'(MaxWidth)) &&
              (c_height_q >= 32'(MinSize)) && (c_height_q <= 32'(MaxHeight)) &&
              (c_levels_q >= 32'd1) && (c_levels_q <= 32'(MaxLevels)) &&
              (c_threshold_q != 8'd0) && (c_bins_q == 8'd32 || c_bins_q == 8'd64) &&
              (32'(c_lw_q[0]) == c_width_q) && (32'(c_lh_q[0]) == c_height_q) &&
              (c_out_addr_q[2:0] == 3'd0) && (c_cand_align_q == 2'd0);
    for (int k = 1; k < MaxLevels; k++) begin
      if (32'(k) < c_levels_q) begin
        if (c_lw_q[k] >= c_lw_q[k-1] || c_lw_q[k] < 16'(FastWindow) || !lw_fits[k])
          regs_ok = 1'b0;
        if (c_lh_q[k] >= c_lh_q[k-1] || c_lh_q[k] < 16'(FastWindow)) regs_ok = 1'b0;
      end
    end
  end

  // ------------------------------------------------------------------------------------------
  // Sequencer.
  // ------------------------------------------------------------------------------------------
  // The pass-1 sequencer, and the pass-2 one's states (its logic is below; the two engines and
  // when a frame must wait for the last one's done are in the header).
  typedef enum logic [3:0] {
    StIdle,
    StCheck,   // validity registered
    StArea,    // area of level k (the multiplier, registered)
    StOffset,  // offset_k, level k's first offset, running sum
    StPtr,     // level k's stream pointer
    StDecide,  // refused, or wait for pass 2 if the frame must, then pass 1
    StPass1,
    StDrain,   // an aborted frame: let the units run dry, then flush the writers
    StFlush,
    StHand,    // until pass 2 is free: the frame goes to it
    StTail     // until kpa_detect has emitted the frame's kept records: the end mark, status
  } state_e;

  typedef enum logic [2:0] {
    P2Idle,
    P2Run,     // jobs from the kept queue up to the frame's end mark, records
    P2Header,  // the header words into the serializer
    P2HdrWait, // until the header has its B response
    P2Finish,
    P2Done
  } p2_state_e;

  state_e    state_q;
  p2_state_e p2_state_q;
  logic      p2_busy, hand, p1_refused_q, p1_aborted_q, conflict_q, tail_go;
  logic [2:0]  chk_k_q;
  logic [LvlBits-1:0] chk_lvl;  // chk_k_q as an index (below MaxLevels)
  assign chk_lvl = LvlBits'(chk_k_q);
  logic        valid_q;
  logic [21:0] area_q;
  logic [31:0] sum_q;             // sum of the areas of the levels below chk_k_q
  // The level chain's rates (hls::RegsValid): each enabled level k >= 1 at most 5/6 of level
  // k-1 plus 2 pixels in each direction, 6 w_k <= 5 w_(k-1) + 12 (ORB's pyramid is within
  // 5/6 plus one), so that the levels sharing a FAST score unit (kpa_detect) bring it at most
  // the pixels they bring on ORB's pyramid. Checked a level at a time over the area loop: the
  // level's size is registered in StArea (cur_*), compared with the level before's (prev_*)
  // in StOffset; chain_ok_q is final in StPtr of the last level.
  logic [10:0] cur_w_q, cur_h_q, prev_w_q, prev_h_q;
  logic        chain_ok_q;

  function automatic logic chain_over(logic [10:0] cur, logic [10:0] prev);  // 6c > 5p + 12
    chain_over = (14'(cur) << 2) + (14'(cur) << 1) > (14'(prev) << 2) + 14'(prev) + 14'd12;
  endfunction
  logic        fits_q;            // LEVEL_BYTES >= sum_q, a cycle late: the levels fit in
                                  // StDecide (sum_q is final from StPtr of the last level)
  logic [OffWidth-1:0] lvl_tmp_q; // level k's first offset
  logic [31:0] off_q [MaxLevels];
  logic [21:0] lvl_area_q [MaxLevels];
  logic [5:0]  drain_q;
  logic        pass1_done, det_aborted, writer_hold, reader_busy;
  logic        det_started_q, det_done_q, det_err_clear;
  logic [3:0]  det_err;
  logic        det_idle, det_done;

  assign core_idle     = (state_q == StIdle) && (p2_state_q == P2Idle);
  assign core_ready    = (state_q == StIdle);
  assign done          = (p2_state_q == P2Done);
  assign p2_busy       = (p2_state_q != P2Idle);
  assign hand          = (state_q == StHand) && !p2_busy;
  assign det_err_clear = (state_q == StCheck);
  // kpa_detect went back to idle without done: the frame was aborted.
  assign det_aborted   = det_started_q && det_idle && !det_done_q && (det_err != '0);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q        <= StIdle;
      chk_k_q        <= '0;
      valid_q        <= 1'b0;
      chain_ok_q     <= 1'b0;
      cur_w_q        <= '0;
      cur_h_q        <= '0;
      prev_w_q       <= '0;
      prev_h_q       <= '0;
      area_q         <= '0;
      sum_q          <= '0;
      lvl_tmp_q      <= '0;
      drain_q        <= '0;
      p1_refused_q   <= 1'b0;
      p1_aborted_q   <= 1'b0;
      c_width_q      <= '0;
      c_height_q     <= '0;
      c_levels_q     <= '0;
      c_level_bytes_q <= '0;
      c_cand_cap_q   <= '0;
      c_out_cap_q    <= '0;
      c_threshold_q  <= '0;
      c_bins_q       <= '0;
      c_from_mem_q   <= 1'b0;
      c_frame_addr_q <= '0;
      c_level_addr_q <= '0;
      c_out_addr_q   <= '0;
      c_cand_align_q <= '0;
      for (int k = 0; k < MaxLevels; k++) begin
        c_lw_q[k]       <= '0;
        c_lh_q[k]       <= '0;
        c_lf_q[k]       <= '0;
        off_q[k]        <= '0;
        lvl_area_q[k]   <= '0;
      end
    end else begin
      unique case (state_q)
        StIdle: if (start) begin
          c_width_q       <= r_width;
          c_height_q      <= r_height;
          c_levels_q      <= r_levels;
          c_threshold_q   <= r_threshold[7:0];
          c_bins_q        <= r_bins[7:0];
          c_from_mem_q    <= r_input[kpa_regmap_pkg::InputFromMemoryBit];
          c_level_bytes_q <= r_level_bytes;
          c_cand_cap_q    <= r_cand_capacity;
          c_out_cap_q     <= r_out_capacity;
          c_frame_addr_q  <= r_frame_addr;
          c_level_addr_q  <= r_level_addr;
          c_out_addr_q    <= r_out_addr;
          c_cand_align_q  <= r_cand_addr[1:0];
          for (int k = 0; k < MaxLevels; k++) begin
            c_lw_q[k] <= r_lw[32*k +: 16];
            c_lh_q[k] <= r_lh[32*k +: 16];
            c_lf_q[k] <= r_lf[32*k +: 16];
          end
          state_q <= StCheck;
        end
        StCheck: begin
          valid_q      <= regs_ok;
          chain_ok_q   <= 1'b1;
          chk_k_q      <= '0;
          sum_q        <= '0;
          p1_refused_q <= 1'b0;
          p1_aborted_q <= 1'b0;
          state_q      <= StArea;
        end
        StArea: begin
          // Only levels in use add to the sum (unused sizes may be anything).
          area_q  <= lvl_on_q[chk_lvl] ? 22'(c_lw_q[chk_lvl][10:0]) * 22'(c_lh_q[chk_lvl][10:0])
                                     : '0;
          cur_w_q <= c_lw_q[chk_lvl][10:0];
          cur_h_q <= c_lh_q[chk_lvl][10:0];
          state_q <= StOffset;
        end
        StOffset: begin
          off_q[chk_lvl]      <= sum_q;
          lvl_area_q[chk_lvl] <= area_q;
          lvl_tmp_q           <= OffWidth'(c_level_addr_q[2:0]) + OffWidth'(sum_q);
          sum_q               <= sum_q + 32'(area_q);
          prev_w_q            <= cur_w_q;
          prev_h_q            <= cur_h_q;
          if (chk_k_q != '0 && lvl_on_q[chk_lvl] &&
              (chain_over(cur_w_q, prev_w_q) || chain_over(cur_h_q, prev_h_q)))
            chain_ok_q <= 1'b0;
          state_q             <= StPtr;
        end
        StPtr: begin
          chk_k_q <= chk_k_q + 1'b1;
          state_q <= (chk_k_q == 3'(MaxLevels - 1)) ? StDecide : StArea;
        end
        StDecide: begin
          if (!(valid_q && fits_q && chain_ok_q)) begin
            p1_refused_q <= 1'b1;
            state_q      <= StHand;
          end else if (!p2_busy || (!c_from_mem_q && !conflict_q)) begin
            state_q <= StPass1;
          end
        end
        StPass1: begin
          if (det_aborted) begin
            p1_aborted_q <= 1'b1;
            state_q      <= StDrain;
          end else if (pass1_done) begin
            state_q <= StHand;
          end
          drain_q <= '0;
        end
        StDrain: begin
          drain_q <= drain_q + 1'b1;
          if (drain_q == 6'(DrainCycles)) state_q <= StFlush;
        end
        StFlush: if (bytes_acked_q && !reader_busy) state_q <= StHand;
        StHand:  if (hand) state_q <= StTail;
        StTail:  if (tail_go) state_q <= StIdle;
        default: state_q <= StIdle;
      endcase
    end
  end

  // The comparison in a register of its own, so that its carry chain does not lie in series
  // with StDecide's decisions (the start of the frame reader fans out to its registers).
  always_ff @(posedge clk_i) fits_q <= c_level_bytes_q >= sum_q;

  // The windows of the frame in pass 1 against those of the frame in pass 2 (p_*, below), in
  // registered steps: the operands are stable from a cycle after the accepted start (c_*) and
  // from the hand-over (p_*), and StDecide comes some 25 cycles after the start, while pass 2
  // cannot take another frame. An empty window counts as meeting one it lies in.
  logic [63:0] c_level_end_q, c_out_end_q;
  logic [63:0] p_level_addr_q, p_out_addr_q;
  logic [63:0] p_level_end_q, p_out_end_q;
  logic [3:0]  below_q;  // pairwise "a begins below b's end"
  always_ff @(posedge clk_i) begin
    c_level_end_q <= c_level_addr_q + 64'(c_level_bytes_q);
    // 48 x capacity as 32 x + 16 x: two shifts and an adder, not a multiplier.
    c_out_end_q   <= c_out_addr_q + 64'(HeaderWords) * 8 + (64'(c_out_cap_q) << 5) +
                     (64'(c_out_cap_q) << 4);
    below_q <= {c_level_addr_q < p_level_end_q, p_level_addr_q < c_level_end_q,
                c_level_addr_q < p_out_end_q,   p_out_addr_q < c_level_end_q};
    conflict_q <= (below_q[3] && below_q[2]) || (below_q[1] && below_q[0]);
  end

  // Write fences on kpa_mem_writer's burst counters (B responses come in AW order): once the
  // byte ports are empty after the frame's last pixel, every image burst is among the bursts
  // taken so far, and the images are in memory when that many have their B. Pass 1 ends there
  // (while pass 2's records may still be on their way), and likewise pass 2 for the records
  // and the header on the word port.
  logic        w_bytes_empty, w_word_empty;
  logic [31:0] w_taken, w_acked;
  logic [31:0] fence_q, wfence_q;
  logic        fence_set_q, bytes_acked_q, wfence_set_q, words_acked_q, wfence_arm;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      fence_q       <= '0;
      fence_set_q   <= 1'b0;
      bytes_acked_q <= 1'b0;
    end else if (state_q == StCheck) begin
      fence_set_q   <= 1'b0;
      bytes_acked_q <= 1'b0;
    end else begin
      if (!fence_set_q && (state_q == StPass1 || state_q == StFlush) && (&s_done_q) &&
          s_flush_q == '0 && w_bytes_empty) begin
        fence_set_q <= 1'b1;
        fence_q     <= w_taken;
      end
      bytes_acked_q <= fence_set_q && ($signed(w_acked - fence_q) >= 32'sd0);
    end
  end

  // ------------------------------------------------------------------------------------------
  // Input: the AXI4-Stream video or the frame reader.
  // ------------------------------------------------------------------------------------------
  logic        det_s_valid, det_s_ready, det_s_user, det_s_last;
  logic [7:0]  det_s_data;
  logic        in_gate, in_sof_seen_q, in_closed_q;
  logic [31:0] in_beats_q;
  logic        rd_start, rd_valid, rd_ready, rd_user, rd_last;
  logic [7:0]  rd_data;
  logic        rd_arvalid, rd_rready;
  logic [63:0] rd_araddr;
  logic [7:0]  rd_arlen;

  assign rd_start = (state_q == StDecide) && valid_q && fits_q && chain_ok_q &&
                    c_from_mem_q && !p2_busy;
  // The frame reader has AR/R from the start of its pass 1 to its end; pass 2 is idle then
  // (asserted: a_ar_exclusive).
  logic ar_reader;
  assign ar_reader = c_from_mem_q && (state_q == StPass1 || state_q == StDrain ||
                                      state_q == StFlush);

  kpa_frame_reader u_reader (
    .clk_i,
    .rst_ni,
    .start_i  (rd_start),
    .addr_i   (c_frame_addr_q),
    .width_i  (c_lw_q[0][CoordWidth-1:0]),
    .height_i (c_lh_q[0][CoordWidth-1:0]),
    .bytes_i  (32'(lvl_area_q[0])),
    .arvalid_o(rd_arvalid),
    .arready_i(m_axi_arready_i && ar_reader),
    .araddr_o (rd_araddr),
    .arlen_o  (rd_arlen),
    .rvalid_i (m_axi_rvalid_i && ar_reader),
    .rready_o (rd_rready),
    .rdata_i  (m_axi_rdata_i),
    .m_valid_o(rd_valid),
    .m_ready_i(rd_ready),
    .m_data_o (rd_data),
    .m_user_o (rd_user),
    .m_last_o (rd_last),
    .busy_o   (reader_busy)
  );

  // The camera input is open during pass 1 from the start until the frame's last beat (counted
  // from its start of frame) or an abort.
  // While the memory writer holds (its FIFOs are close to full), no new beat is offered to
  // kpa_detect; a beat already offered stays offered until taken (AXI4-Stream).
  logic det_stuck_q, det_pass;
  assign det_pass        = !writer_hold || det_stuck_q;
  assign in_gate         = (state_q == StPass1) && !c_from_mem_q && !in_closed_q && det_pass;
  assign det_s_valid     = c_from_mem_q ? (rd_valid && det_pass) : (s_axis_tvalid_i && in_gate);
  assign det_s_data      = c_from_mem_q ? rd_data : s_axis_tdata_i;
  assign det_s_user      = c_from_mem_q ? rd_user : s_axis_tuser_i;
  assign det_s_last      = c_from_mem_q ? rd_last : s_axis_tlast_i;
  assign s_axis_tready_o = in_gate && det_s_ready;
  assign rd_ready        = c_from_mem_q && det_s_ready && det_pass;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) det_stuck_q <= 1'b0;
    else det_stuck_q <= det_s_valid && !det_s_ready;
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      in_sof_seen_q <= 1'b0;
      in_closed_q   <= 1'b0;
      in_beats_q    <= '0;
    end else if (state_q == StCheck) begin
      in_sof_seen_q <= 1'b0;
      in_closed_q   <= 1'b0;
      in_beats_q    <= '0;
    end else if (s_axis_tvalid_i && s_axis_tready_o) begin
      if (s_axis_tuser_i || in_sof_seen_q) begin
        in_sof_seen_q <= 1'b1;
        in_beats_q    <= in_beats_q + 1'b1;
        if (in_beats_q + 1 == 32'(lvl_area_q[0])) in_closed_q <= 1'b1;
      end
    end else if (det_err != '0) begin
      in_closed_q <= 1'b1;
    end
  end

  // ------------------------------------------------------------------------------------------
  // Detection front end.
  // ------------------------------------------------------------------------------------------
  logic                            det_m_valid, det_m_ready, det_m_last;
  logic [63:0]                     det_m_data;
  logic [31:0]                     det_drop_count, det_cand_dropped, det_kept_count;
  logic [MaxLevels-1:0]            det_overflow;
  logic [MaxLevels*32-1:0]         det_cand_count;
  logic [MaxLevels*9-1:0]          det_cutoff;
  logic                            det_frame_start;
  logic [MaxLevels-1:0]            det_lvl_valid, det_cand_valid;
  logic [MaxLevels*8-1:0]          det_lvl_pix;
  logic [MaxLevels*RecWidth-1:0]   det_cand_data;
  logic [$clog2(4 + 1)-1:0]        det_fifo_max;

  kpa_detect #(
    .MaxWidth (MaxWidth),
    .MaxHeight(MaxHeight),
    .MaxLevels(MaxLevels),
    .CandDepth(CandDepth)
  ) u_detect (
    .clk_i,
    .rst_ni,
    .s_axis_tvalid_i(det_s_valid),
    .s_axis_tready_o(det_s_ready),
    .s_axis_tdata_i (det_s_data),
    .s_axis_tuser_i (det_s_user),
    .s_axis_tlast_i (det_s_last),
    .m_axis_tvalid_o(det_m_valid),
    .m_axis_tready_i(det_m_ready),
    .m_axis_tdata_o (det_m_data),
    .m_axis_tlast_o (det_m_last),
    .levels_i       (d_levels),
    .threshold_i    (c_threshold_q),
    .level_width_i  (d_lw),
    .level_height_i (d_lh),
    .features_i     (d_lf),
    .capacity_i     (d_capacity),
    .err_clear_i    (det_err_clear),
    .idle_o         (det_idle),
    .done_o         (det_done),
    .err_o          (det_err),
    .drop_count_o   (det_drop_count),
    .overflow_o     (det_overflow),
    .cand_dropped_o (det_cand_dropped),
    .cand_count_o   (det_cand_count),
    /* verilator lint_off PINCONNECTEMPTY */
    .cand_stored_o  (),  // the memory's fill, for the harness; CAND_COUNT and CAND_DROPPED suffice
    /* verilator lint_on PINCONNECTEMPTY */
    .kept_count_o   (det_kept_count),
    .cutoff_o       (det_cutoff),
    .out_fifo_max_o (det_fifo_max),
    /* verilator lint_off PINCONNECTEMPTY */
    .share_max_o    (),  // the share FIFOs' largest use, for the detection harness
    /* verilator lint_on PINCONNECTEMPTY */
    .frame_start_o  (det_frame_start),
    .lvl_valid_o    (det_lvl_valid),
    .lvl_pix_o      (det_lvl_pix),
    .cand_valid_o   (det_cand_valid),
    .cand_data_o    (det_cand_data)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      det_started_q <= 1'b0;
      det_done_q    <= 1'b0;
    end else if (state_q == StCheck) begin
      det_started_q <= 1'b0;
      det_done_q    <= 1'b0;
    end else begin
      if (det_frame_start) det_started_q <= 1'b1;
      if (det_done) det_done_q <= 1'b1;
    end
  end

  // ------------------------------------------------------------------------------------------
  // Level streams to memory.
  // ------------------------------------------------------------------------------------------
  logic [NumStreams-1:0]    s_valid, s_flush;
  logic [NumStreams*OffWidth-1:0] s_off;
  logic [NumStreams*8-1:0]  s_data;
  logic [NumStreams-1:0]    s_done_q, s_flush_q;
  logic [OffWidth-1:0]      ptr_q [NumStreams];
  logic [21:0]              lcnt_q [MaxLevels];
  logic                     force_flush;

  // An aborted frame: every stream not complete is flushed once the units ran dry.
  assign force_flush = (state_q == StDrain) && (drain_q == 6'(DrainCycles));

  for (genvar k = 0; k < MaxLevels; k++) begin : g_stream
    logic lv;

    // Level k: contiguous bytes from LEVEL_ADDR + offset_k, at most w_k * h_k.
    assign lv = det_lvl_valid[k] && !s_done_q[k] && (state_q == StPass1 || state_q == StDrain);
    assign s_valid[k]          = lv;
    assign s_off[OffWidth*k +: OffWidth] = ptr_q[k];
    assign s_data[8*k +: 8]    = det_lvl_pix[8*k +: 8];
    assign s_flush[k]          = s_flush_q[k] || (force_flush && !s_done_q[k] && lvl_on_q[k]);

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        ptr_q[k]     <= '0;
        lcnt_q[k]    <= '0;
        s_done_q[k]  <= 1'b0;
        s_flush_q[k] <= 1'b0;
      end else begin
        s_flush_q[k] <= 1'b0;
        if (state_q == StPtr && chk_k_q == 3'(k)) begin
          ptr_q[k]  <= lvl_tmp_q;
          lcnt_q[k] <= '0;
          // Levels not in use are complete from the start.
          s_done_q[k] <= !lvl_on_q[k];
        end
        if (lv) begin
          ptr_q[k]  <= ptr_q[k] + 1'b1;
          lcnt_q[k] <= lcnt_q[k] + 1'b1;
          if (lcnt_q[k] + 1 == lvl_area_q[k]) begin
            s_done_q[k]  <= 1'b1;
            s_flush_q[k] <= 1'b1;
          end
        end
        if (force_flush) s_done_q[k] <= 1'b1;
      end
    end

`ifndef SYNTHESIS
    a_level_size: assert property (@(posedge clk_i) disable iff (!rst_ni)
        det_lvl_valid[k] && state_q == StPass1 |-> !s_done_q[k]);
`endif
  end

  // ------------------------------------------------------------------------------------------
  // The kept queue: kpa_detect's kept records, each frame's closed by an end mark (pushed in
  // StTail, after kpa_detect has emitted the frame), in a block-RAM FIFO of KeptDepth. It
  // frees kpa_detect for the next frame while pass 2 still describes this one; a frame with
  // more kept records than fit waits, in kpa_detect's emitter, for pass 2 to take them.
  // Entry: {end mark, level, score, y, x}.
  // ------------------------------------------------------------------------------------------
  localparam int unsigned KeptWidth = 1 + 3 + 8 + 2 * CoordWidth;
  logic                 kq_in_valid, kq_in_ready, kq_out_valid, kq_out_ready, kq_mark_push;
  logic [KeptWidth-1:0] kq_in_data, kq_out_data;
  logic [$clog2(KeptDepth + 3 + 1)-1:0] kq_usage;

  assign kq_mark_push = (state_q == StTail) && tail_go;
  assign det_m_ready  = kq_in_ready && !kq_mark_push;
  assign kq_in_valid  = (det_m_valid && !kq_mark_push) || kq_mark_push;
  assign kq_in_data   = kq_mark_push ? {1'b1, (KeptWidth - 1)'(0)}
                                     : {1'b0, det_m_data[34:32], det_m_data[47:40],
                                        det_m_data[26:16], det_m_data[10:0]};
  // StTail ends once kpa_detect is through with the frame (done, or never started: refused,
  // or aborted) and the queue has room for the end mark.
  assign tail_go = kq_in_ready &&
                   (p1_refused_q || (p1_aborted_q ? det_idle : det_done_q));

  kpa_ram_fifo #(.Width(KeptWidth), .Depth(KeptDepth)) u_kept (
    .clk_i,
    .rst_ni,
    .in_valid_i (kq_in_valid),
    .in_ready_o (kq_in_ready),
    .in_data_i  (kq_in_data),
    .out_valid_o(kq_out_valid),
    .out_ready_i(kq_out_ready),
    .out_data_o (kq_out_data),
    .usage_o    (kq_usage)
  );

  // ------------------------------------------------------------------------------------------
  // Pass 2: the frame handed over (its configuration and pass-1 status in p_*), jobs,
  // describe, records, header, done.
  // ------------------------------------------------------------------------------------------
  logic [63:0] p_start_q;           // cycle of the frame's accepted start
  logic [31:0] p_out_cap_q;
  logic        p_bins64_q, p_refused_q, p_status_valid_q, p_mark_q;
  logic [15:0] p_lw_q [MaxLevels];
  logic [31:0] p_off_q [MaxLevels];
  logic [31:0] p_cand_q [MaxLevels];
  logic [31:0] p_counted_q [MaxLevels];  // kpa_detect's count: the candidates but the dropped
  logic [8:0]  p_cutoff_q [MaxLevels];
  logic [MaxLevels-1:0] p_lvl_on_q;
  logic [31:0] p_flags_q, p_stream_err_q;
  logic        p2_end;

  logic        job_valid_q, job_fire, job_ready, job_load, job_drop, m_fire, kq_rec;
  logic [10:0] job_x_q, job_y_q, job_stride_q;
  logic [3:0]  job_level_q;
  logic [7:0]  job_score_q;
  logic [63:0] job_image_q;
  logic [31:0] jobs_q, recs_q, dropped_q;
  logic [31:0] kept_q [MaxLevels];
  logic [2:0]  m_level;
  logic [LvlBits-1:0] m_lvl;  // m_level as an index (below MaxLevels)

  assign m_level      = kq_out_data[32:30];
  assign m_lvl        = LvlBits'(m_level);
  assign job_fire     = job_valid_q && job_ready;
  // An entry is taken in P2Run, up to the frame's end mark, when the job register is free (or
  // frees now); a record becomes a job while out_mem has room, else it is dropped and counted.
  assign kq_out_ready = (p2_state_q == P2Run) && !p_mark_q && (!job_valid_q || job_fire);
  assign m_fire       = kq_out_valid && kq_out_ready;
  assign kq_rec       = m_fire && !kq_out_data[KeptWidth-1];
  assign job_load     = kq_rec && (jobs_q < p_out_cap_q);
  assign job_drop     = kq_rec && !(jobs_q < p_out_cap_q);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      job_valid_q  <= 1'b0;
      job_x_q      <= '0;
      job_y_q      <= '0;
      job_stride_q <= '0;
      job_level_q  <= '0;
      job_score_q  <= '0;
      job_image_q  <= '0;
      jobs_q       <= '0;
      dropped_q    <= '0;
      p_mark_q     <= 1'b0;
      for (int k = 0; k < MaxLevels; k++) kept_q[k] <= '0;
    end else if (hand) begin
      jobs_q    <= '0;
      dropped_q <= '0;
      p_mark_q  <= 1'b0;
      for (int k = 0; k < MaxLevels; k++) kept_q[k] <= '0;
    end else begin
      if (job_fire) job_valid_q <= 1'b0;
      if (m_fire && kq_out_data[KeptWidth-1]) p_mark_q <= 1'b1;
      if (kq_rec) kept_q[m_lvl] <= kept_q[m_lvl] + 1'b1;
      if (job_drop) dropped_q <= dropped_q + 1'b1;
      if (job_load) begin
        job_valid_q  <= 1'b1;
        jobs_q       <= jobs_q + 1'b1;
        job_x_q      <= kq_out_data[10:0];
        job_y_q      <= kq_out_data[21:11];
        job_level_q  <= {1'b0, m_level};
        job_score_q  <= kq_out_data[29:22];
        job_stride_q <= p_lw_q[m_lvl][CoordWidth-1:0];
        job_image_q  <= p_level_addr_q + 64'(p_off_q[m_lvl]);
      end
    end
  end

  // The describe engines: two, each with its own read port (engine 0 on m_axi, engine 1 on
  // m_axi1, a read-only master), so that the description reads twice the words a cycle. Jobs
  // go to engine 0, 1, 0, 1, ... (job_eng_q) and records are taken from them in the same order
  // (rec_eng_q), so they leave in the order of the kept queue, as from one engine. Both start
  // at engine 0 at the hand-over (the frame before has taken all its records then).
  localparam int unsigned Engines = 2;
  logic [Engines-1:0] eng_job_valid, eng_job_ready, eng_rec_valid, eng_rec_ready;
  logic [Engines-1:0] dr_req_valid, dr_req_ready, dr_data_valid, dr_data_ready, dr_arvalid;
  logic [63:0]        dr_req_addr [Engines];
  logic [3:0]         dr_req_beats [Engines];
  logic [63:0]        dr_rdata [Engines];
  logic [63:0]        dr_araddr [Engines];
  logic [7:0]         dr_arlen [Engines];
  logic [Engines-1:0] dr_arready;
  logic [383:0]       eng_rec_data [Engines];
  logic               job_eng_q, rec_eng_q;
  logic               rec_valid, rec_ready;
  logic [383:0]       rec_data;

  assign job_ready = eng_job_ready[job_eng_q];
  assign rec_valid = eng_rec_valid[rec_eng_q];
  assign rec_data  = eng_rec_data[rec_eng_q];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      job_eng_q <= 1'b0;
      rec_eng_q <= 1'b0;
    end else if (hand) begin
      job_eng_q <= 1'b0;
      rec_eng_q <= 1'b0;
    end else begin
      if (job_fire) job_eng_q <= !job_eng_q;
      if (rec_valid && rec_ready) rec_eng_q <= !rec_eng_q;
    end
  end

  assign dr_rdata[0]      = m_axi_rdata_i;
  assign dr_rdata[1]      = m_axi1_rdata_i;
  assign dr_data_valid[0] = m_axi_rvalid_i && !ar_reader;
  assign dr_data_valid[1] = m_axi1_rvalid_i;
  assign dr_arready[0]    = m_axi_arready_i && !ar_reader;
  assign dr_arready[1]    = m_axi1_arready_i;

  // The pattern table, one for both engines: a read port each (the two ports of its block
  // RAMs).
  logic [13:0] pat_addr [Engines];
  logic [31:0] pat_data [Engines];

  kpa_describe_pattern #(
    .PatternFileQuarter(PatternFileQuarter), .PatternFile64(PatternFile64),
    .PatternFile32(PatternFile32)
  ) u_pattern (
    .clk_i,
    .addr_a_i(pat_addr[0]),
    .data_a_o(pat_data[0]),
    .addr_b_i(pat_addr[1]),
    .data_b_o(pat_data[1])
  );

  for (genvar e = 0; e < Engines; e++) begin : g_engine
    assign eng_job_valid[e] = job_valid_q && (job_eng_q == 1'(e));
    assign eng_rec_ready[e] = rec_ready && (rec_eng_q == 1'(e));

    kpa_describe u_describe (
      .clk_i,
      .rst_ni,
      .job_valid_i      (eng_job_valid[e]),
      .job_ready_o      (eng_job_ready[e]),
      .job_x_i          (job_x_q),
      .job_y_i          (job_y_q),
      .job_level_i      (job_level_q),
      .job_score_i      (job_score_q),
      .job_bins64_i     (p_bins64_q),
      .job_stride_i     (job_stride_q),
      .job_image_addr_i (job_image_q),
      .rd_req_valid_o   (dr_req_valid[e]),
      .rd_req_ready_i   (dr_req_ready[e]),
      .rd_req_addr_o    (dr_req_addr[e]),
      .rd_req_beats_o   (dr_req_beats[e]),
      .rd_data_valid_i  (dr_data_valid[e]),
      .rd_data_ready_o  (dr_data_ready[e]),
      .rd_data_i        (dr_rdata[e]),
      .rec_valid_o      (eng_rec_valid[e]),
      .rec_ready_i      (eng_rec_ready[e]),
      .rec_data_o       (eng_rec_data[e]),
      .pat_addr_o       (pat_addr[e]),
      .pat_data_i       (pat_data[e])
    );

    // Its reads -> AR, split where a request crosses a 4 KiB page.
    kpa_accel_rd_split u_rd_split (
      .clk_i,
      .rst_ni,
      .en_i        (p2_state_q == P2Run),
      .req_valid_i (dr_req_valid[e]),
      .req_ready_o (dr_req_ready[e]),
      .req_addr_i  (dr_req_addr[e]),
      .req_beats_i (dr_req_beats[e]),
      .arvalid_o   (dr_arvalid[e]),
      .arready_i   (dr_arready[e]),
      .araddr_o    (dr_araddr[e]),
      .arlen_o     (dr_arlen[e])
    );
  end

  // AR and R of m_axi: the frame reader in its pass 1, else describe engine 0.
  assign m_axi_arvalid_o = ar_reader ? rd_arvalid : dr_arvalid[0];
  assign m_axi_araddr_o  = ar_reader ? rd_araddr : dr_araddr[0];
  assign m_axi_arlen_o   = ar_reader ? rd_arlen : dr_arlen[0];
  assign m_axi_arsize_o  = 3'd3;
  assign m_axi_arburst_o = 2'b01;
  assign m_axi_rready_o  = ar_reader ? rd_rready : dr_data_ready[0];
  // m_axi1: describe engine 1.
  assign m_axi1_arvalid_o = dr_arvalid[1];
  assign m_axi1_araddr_o  = dr_araddr[1];
  assign m_axi1_arlen_o   = dr_arlen[1];
  assign m_axi1_arsize_o  = 3'd3;
  assign m_axi1_arburst_o = 2'b01;
  assign m_axi1_rready_o  = dr_data_ready[1];

  // Records -> words: record i at OUT_ADDR + 16 + 48 i, one burst of 6 words (split at a
  // page); after the last record (or the flush of an aborted frame) the header, 2 words at
  // OUT_ADDR: {OUT_DROPPED, OUT_COUNT}, {HeaderMagic, the STATUS flags as of now} (hls::
  // PackHeader). A refused frame writes none.
  localparam logic [31:0] HeaderMagic = 32'h3141_504B;  // "KPA1", hls::kHeaderMagic
  logic        ser_busy_q, ser_hdr_q, word_valid, word_ready;
  logic [2:0]  ser_idx_q, ser_last;
  logic [383:0] ser_rec_q;
  logic [60:0] out_wa_q, hdr_wa_q;
  logic [31:0] frame_flags;

  assign rec_ready  = !ser_busy_q && (p2_state_q != P2Header);
  assign word_valid = ser_busy_q;
  assign ser_last   = ser_hdr_q ? 3'd1 : 3'd5;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      ser_busy_q <= 1'b0;
      ser_hdr_q  <= 1'b0;
      ser_idx_q  <= '0;
      ser_rec_q  <= '0;
      out_wa_q   <= '0;
      hdr_wa_q   <= '0;
      recs_q     <= '0;
    end else if (hand) begin
      out_wa_q <= c_out_addr_q[63:3] + 61'(HeaderWords);
      hdr_wa_q <= c_out_addr_q[63:3];
      recs_q   <= '0;
    end else begin
      if (rec_valid && rec_ready) begin
        ser_busy_q <= 1'b1;
        ser_hdr_q  <= 1'b0;
        ser_idx_q  <= '0;
        ser_rec_q  <= rec_data;
        recs_q     <= recs_q + 1'b1;
      end
      if (p2_state_q == P2Header) begin
        ser_busy_q        <= 1'b1;
        ser_hdr_q         <= 1'b1;
        ser_idx_q         <= '0;
        ser_rec_q[127:0]  <= {HeaderMagic, frame_flags, dropped_q, recs_q};
      end
      if (word_valid && word_ready) begin
        if (ser_hdr_q) hdr_wa_q <= hdr_wa_q + 1'b1;
        else out_wa_q <= out_wa_q + 1'b1;
        ser_idx_q <= ser_idx_q + 1'b1;
        if (ser_idx_q == ser_last) ser_busy_q <= 1'b0;
      end
    end
  end

  // ------------------------------------------------------------------------------------------
  // Memory writer: the level streams of pass 1, the records and header of pass 2.
  // ------------------------------------------------------------------------------------------
  logic        writer_fault;
  logic        writer_bresp_err;

  // Bursts of up to 8 beats, not 16: a byte port's command is pushed after its burst's last
  // word, so a 16-beat burst of level 0 (a byte a clock) would sit 128 cycles in its FIFO
  // before it could go. FIFOs of 128 words and 16 bursts a byte port, for the bursts of all
  // levels' lines in flight at once; levels 3 and up have FIFOs of 64 words (their streams
  // bring at most 0.58 of level 0's bytes in any input row, docs/sharing.md's "peak in W
  // cycles"); the cycles the writer holds the input are measured by
  // rtl_accel_bench (docs/rtl.md, "Memory traffic of a frame"). The word port (records and
  // header) has back-pressure and at most 6 words a record every few hundred cycles: 32/8.
  kpa_mem_writer #(
    .NumBytePorts(NumStreams), .MaxBeats(8), .DataDepth(128), .SmallFrom(3),
    .SmallDataDepth(64), .CmdDepth(16),
    .WordDataDepth(32), .WordCmdDepth(8), .OffWidth(OffWidth), .BasePorts(MaxLevels)
  ) u_writer (
    .clk_i,
    .rst_ni,
    .byte_valid_i(s_valid),
    .byte_off_i  (s_off),
    .byte_base_i (c_level_addr_q),
    .byte_data_i (s_data),
    .byte_flush_i(s_flush),
    .word_valid_i(word_valid),
    .word_ready_o(word_ready),
    .word_waddr_i(ser_hdr_q ? hdr_wa_q : out_wa_q),
    .word_data_i (ser_rec_q[64*ser_idx_q +: 64]),
    .word_close_i(ser_idx_q == ser_last),
    .awvalid_o   (m_axi_awvalid_o),
    .awready_i   (m_axi_awready_i),
    .awaddr_o    (m_axi_awaddr_o),
    .awlen_o     (m_axi_awlen_o),
    .wvalid_o    (m_axi_wvalid_o),
    .wready_i    (m_axi_wready_i),
    .wdata_o     (m_axi_wdata_o),
    .wstrb_o     (m_axi_wstrb_o),
    .wlast_o     (m_axi_wlast_o),
    .bvalid_i    (m_axi_bvalid_i),
    .bready_o    (m_axi_bready_o),
    .bresp_i     (m_axi_bresp_i),
    .bytes_empty_o(w_bytes_empty),
    .word_empty_o(w_word_empty),
    .taken_o     (w_taken),
    .acked_o     (w_acked),
    .hold_o      (writer_hold),
    .fault_o     (writer_fault),
    .bresp_err_o (writer_bresp_err)
  );
  assign m_axi_awsize_o  = 3'd3;
  assign m_axi_awburst_o = 2'b01;

  // Pass 1 ends when every stream is complete and its writes have their B (the fence above).
  assign pass1_done = (&s_done_q) && (s_flush_q == '0) && bytes_acked_q && !reader_busy;

  // ------------------------------------------------------------------------------------------
  // Pass 2 sequencer.
  // ------------------------------------------------------------------------------------------
  // The records' (then the header's) fence: armed when the word port has nothing left to take.
  assign p2_end     = p_mark_q && !job_valid_q && (recs_q == jobs_q) && !ser_busy_q;
  assign wfence_arm = ((p2_state_q == P2Run && p2_end) || (p2_state_q == P2HdrWait &&
                       !ser_busy_q)) && w_word_empty;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      wfence_q      <= '0;
      wfence_set_q  <= 1'b0;
      words_acked_q <= 1'b0;
    end else if (hand || p2_state_q == P2Header) begin
      wfence_set_q  <= 1'b0;
      words_acked_q <= 1'b0;
    end else begin
      if (!wfence_set_q && wfence_arm) begin
        wfence_set_q <= 1'b1;
        wfence_q     <= w_taken;
      end
      words_acked_q <= wfence_set_q && ($signed(w_acked - wfence_q) >= 32'sd0);
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) p2_state_q <= P2Idle;
    else begin
      unique case (p2_state_q)
        P2Idle:    if (hand) p2_state_q <= P2Run;
        // A refused frame has no header; the others (an aborted one too) have one.
        P2Run:     if (p2_end && words_acked_q) p2_state_q <= p_refused_q ? P2Finish : P2Header;
        P2Header:  p2_state_q <= P2HdrWait;
        P2HdrWait: if (!ser_busy_q && words_acked_q) p2_state_q <= P2Finish;
        P2Finish:  p2_state_q <= P2Done;
        P2Done:    p2_state_q <= P2Idle;
        default:   p2_state_q <= P2Idle;
      endcase
    end
  end

  // ------------------------------------------------------------------------------------------
  // Status.
  // ------------------------------------------------------------------------------------------
  logic [31:0] cand_q [MaxLevels];
  logic [63:0] now_q, p1_start_q;
  // A memory response other than OKAY, or a write lost in the memory writer (a design fault,
  // asserted never to happen; sticky in the writer): the frame's memory is not to be trusted.
  // While two frames are in flight, both report it.
  logic        p1_bus_err_q, p2_bus_err_q;
  logic        bus_err;
  assign bus_err = writer_bresp_err || writer_fault ||
                   (m_axi_rvalid_i && m_axi_rready_o && m_axi_rresp_i != 2'b00) ||
                   (m_axi1_rvalid_i && m_axi1_rready_o && m_axi1_rresp_i != 2'b00);

  // The flags pass 1 found, taken into p_flags_q at the end of StTail.
  logic [31:0] p1_flags;
  always_comb begin
    p1_flags = '0;
    if ((det_overflow & lvl_on_q) != '0) p1_flags[kpa_regmap_pkg::StatusCandOverflowBit] = 1'b1;
    if (det_drop_count != '0 || det_err[2:0] != '0)
      p1_flags[kpa_regmap_pkg::StatusBadStreamBit] = 1'b1;
    if (det_err[3] || p1_refused_q) p1_flags[kpa_regmap_pkg::StatusBadRegsBit] = 1'b1;
  end

  // The frame's STATUS flags (the header takes them before its own write, STATUS at finish).
  always_comb begin
    frame_flags = p_flags_q;
    if (dropped_q != '0) frame_flags[kpa_regmap_pkg::StatusOutOverflowBit] = 1'b1;
    if (p2_bus_err_q || bus_err) frame_flags[kpa_regmap_pkg::StatusBusErrorBit] = 1'b1;
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      now_q        <= '0;
      p1_start_q   <= '0;
      p1_bus_err_q <= 1'b0;
      p2_bus_err_q <= 1'b0;
      for (int k = 0; k < MaxLevels; k++) cand_q[k] <= '0;
    end else begin
      now_q <= now_q + 1'b1;
      if (state_q == StIdle && start) p1_start_q <= now_q;
      if (state_q == StCheck) p1_bus_err_q <= 1'b0;
      else if (bus_err) p1_bus_err_q <= 1'b1;
      if (hand) p2_bus_err_q <= p1_bus_err_q || bus_err;
      else if (bus_err) p2_bus_err_q <= 1'b1;
      if (state_q == StCheck) begin
        for (int k = 0; k < MaxLevels; k++) cand_q[k] <= '0;
      end
      for (int k = 0; k < MaxLevels; k++)
        if (det_cand_valid[k] && lvl_on_q[k] && state_q != StIdle) cand_q[k] <= cand_q[k] + 1'b1;
    end
  end

  // The frame's configuration for pass 2, at the hand-over; its pass-1 status at the end of
  // StTail (kpa_detect's counts and cut-offs are final then and change with the next frame).
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      p_start_q        <= '0;
      p_out_cap_q      <= '0;
      p_bins64_q       <= 1'b0;
      p_refused_q      <= 1'b0;
      p_level_addr_q   <= '0;
      p_out_addr_q     <= '0;
      p_level_end_q    <= '0;
      p_out_end_q      <= '0;
      p_status_valid_q <= 1'b0;
      p_lvl_on_q       <= '0;
      p_flags_q        <= '0;
      p_stream_err_q   <= '0;
      for (int k = 0; k < MaxLevels; k++) begin
        p_lw_q[k]     <= '0;
        p_off_q[k]    <= '0;
        p_cand_q[k]   <= '0;
        p_counted_q[k] <= '0;
        p_cutoff_q[k] <= '0;
      end
    end else begin
      if (hand) begin
        p_start_q      <= p1_start_q;
        p_out_cap_q    <= c_out_cap_q;
        p_bins64_q     <= (c_bins_q == 8'd64);
        p_refused_q    <= p1_refused_q;
        p_level_addr_q <= c_level_addr_q;
        p_out_addr_q   <= c_out_addr_q;
        p_level_end_q  <= c_level_end_q;
        p_out_end_q    <= c_out_end_q;
        for (int k = 0; k < MaxLevels; k++) begin
          p_lw_q[k]  <= c_lw_q[k];
          p_off_q[k] <= off_q[k];
        end
      end
      if (kq_mark_push) begin
        p_status_valid_q <= det_done_q;
        p_lvl_on_q       <= lvl_on_q;
        p_flags_q        <= p1_flags;
        p_stream_err_q   <= det_drop_count + 32'(det_err[0]) + 32'(det_err[1]) +
                            32'(det_err[2]);
        for (int k = 0; k < MaxLevels; k++) begin
          p_cand_q[k]   <= cand_q[k];
          p_counted_q[k] <= det_cand_count[32*k +: 32];
          p_cutoff_q[k] <= det_cutoff[9*k +: 9];
        end
      end
    end
  end

  // The status registers: the last finished frame's, taken at its P2Finish. Per level: 0 for a
  // refused frame and for levels not in use; the cut-off only of a frame that reached its
  // selection (an aborted frame has none).
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      st_flags_q       <= '0;
      st_out_count_q   <= '0;
      st_out_dropped_q <= '0;
      st_stream_err_q  <= '0;
      st_cycles_q      <= '0;
      for (int k = 0; k < MaxLevels; k++) begin
        st_cand_count_q[k]   <= '0;
        st_cand_dropped_q[k] <= '0;
        st_cutoff_q[k]       <= '0;
        st_kept_q[k]         <= '0;
      end
    end else if (p2_state_q == P2Finish) begin
      st_out_count_q   <= recs_q;
      st_out_dropped_q <= dropped_q;
      st_stream_err_q  <= p_stream_err_q;
      st_cycles_q      <= now_q - p_start_q;
      st_flags_q       <= frame_flags;
      for (int k = 0; k < MaxLevels; k++) begin
        st_cand_count_q[k]   <= p_cand_q[k];
        st_cand_dropped_q[k] <= p_status_valid_q ? p_cand_q[k] - p_counted_q[k] : '0;
        st_cutoff_q[k]       <= (p_status_valid_q && p_lvl_on_q[k]) ? p_cutoff_q[k] : '0;
        st_kept_q[k]         <= kept_q[k];
      end
    end
  end
  for (genvar k = 0; k < MaxLevels; k++) begin : g_status
    assign st_cand_count[32*k +: 32]   = st_cand_count_q[k];
    assign st_cand_dropped[32*k +: 32] = st_cand_dropped_q[k];
    assign st_cutoff[32*k +: 32]       = 32'(st_cutoff_q[k]);
    assign st_kept[32*k +: 32]         = st_kept_q[k];
  end

  logic unused;
  assign unused = &{1'b0, det_m_last, det_m_data[63:48], det_m_data[39:35], det_m_data[31:27],
                    det_m_data[15:11], det_cand_dropped, det_kept_count, det_fifo_max,
                    det_cand_data, m_axi_rlast_i, m_axi1_rlast_i, r_input, kq_usage,
                    r_threshold[31:8], r_bins[31:8], r_cand_addr[63:2], r_lw, r_lh,
                    r_lf};

`ifndef SYNTHESIS
  // The engines' turns start at engine 0 at each hand-over (job_eng_q, rec_eng_q), which is
  // right only if both engines are empty then: every job given has returned its record, and
  // none is offered.
  for (genvar e = 0; e < Engines; e++) begin : g_engine_check
    logic [3:0] held_q;  // jobs given and not yet returned
    logic       give, take, offer;
    assign give  = eng_job_valid[e] && eng_job_ready[e];
    assign take  = eng_rec_valid[e] && eng_rec_ready[e];
    assign offer = eng_rec_valid[e];
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) held_q <= '0;
      else held_q <= held_q + 4'(give) - 4'(take);
    end
    a_eng_idle_at_hand: assert property (@(posedge clk_i) disable iff (!rst_ni)
        hand |-> held_q == '0 && !offer);
  end

  // The frame reader and describe engine 0 never use the read channels together: pass 2 is
  // idle while the reader has them, and the reader is quiet otherwise.
  a_ar_exclusive: assert property (@(posedge clk_i) disable iff (!rst_ni)
      ar_reader ? (p2_state_q == P2Idle && !dr_arvalid[0]) : !rd_arvalid);
  a_ar_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      m_axi_arvalid_o && !m_axi_arready_i |=> m_axi_arvalid_o &&
      $stable({m_axi_araddr_o, m_axi_arlen_o}));
  a_ar_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      m_axi_arvalid_o |-> 32'(m_axi_araddr_o[11:3]) + 32'(m_axi_arlen_o) < 512);
  a_aw_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      m_axi_awvalid_o |-> 32'(m_axi_awaddr_o[11:3]) + 32'(m_axi_awlen_o) < 512);
  // Writes stay inside the windows (whole words): level_mem of the frame in pass 1
  // (and the flush of an aborted frame), out_mem (header and records) of the frame in pass 2.
  function automatic logic in_window(logic [63:0] a, logic [7:0] len, logic [63:0] base,
                                     logic [63:0] bytes);
    logic [63:0] lo, hi;
    lo = {base[63:3], 3'b000};
    hi = (base + bytes + 64'd7) & ~64'd7;
    in_window = (a >= lo) && (a + 64'(len) * 8 + 8 <= hi);
  endfunction
  a_aw_window: assert property (@(posedge clk_i) disable iff (!rst_ni)
      m_axi_awvalid_o |->
      in_window(m_axi_awaddr_o, m_axi_awlen_o, c_level_addr_q, 64'(c_level_bytes_q)) ||
      (p2_busy && in_window(m_axi_awaddr_o, m_axi_awlen_o, p_out_addr_q,
                            64'(HeaderWords) * 8 + 64'(p_out_cap_q) * 48)));
  // No frame in pass 1 writes where the frame in pass 2 reads or writes (StDecide's check).
  a_no_conflict: assert property (@(posedge clk_i) disable iff (!rst_ni)
      state_q == StPass1 && p2_busy |-> !conflict_q && !c_from_mem_q);
  // The header is the frame's last write: no record is taken once it is under way.
  a_header_last: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rec_valid && rec_ready |-> p2_state_q != P2HdrWait);
  a_no_write_refused: assert property (@(posedge clk_i) disable iff (!rst_ni)
      s_valid != '0 |-> state_q == StPass1 || state_q == StDrain);
  a_writer_no_fault: assert property (@(posedge clk_i) disable iff (!rst_ni) !writer_fault);
  a_rec_room: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rec_valid && rec_ready |-> recs_q < p_out_cap_q);
  // One end mark a frame: pass 2 takes nothing past it, and StTail pushes it only after
  // kpa_detect's last record of the frame.
  a_mark_last: assert property (@(posedge clk_i) disable iff (!rst_ni)
      kq_mark_push |-> !det_m_valid);
  a_stream_idle: assert property (@(posedge clk_i) disable iff (!rst_ni)
      s_axis_tready_o |-> state_q == StPass1);
  // lvl_on_q is LEVELS's comparison a cycle late: right but in StCheck, where nothing that
  // reads it is live (no candidate comes before the frame starts).
  for (genvar k = 0; k < MaxLevels; k++) begin : g_lvl_on_check
    a_lvl_on: assert property (@(posedge clk_i) disable iff (!rst_ni)
        state_q != StCheck |-> lvl_on_q[k] == (32'(k) < c_levels_q));
  end
  a_no_cand_in_check: assert property (@(posedge clk_i) disable iff (!rst_ni)
      state_q == StCheck |-> det_cand_valid == '0 && !det_frame_start);
  // fits_q is the comparison of the final sum in StDecide.
  a_fits: assert property (@(posedge clk_i) disable iff (!rst_ni)
      state_q == StDecide |-> fits_q == (c_level_bytes_q >= sum_q));
`endif

endmodule
