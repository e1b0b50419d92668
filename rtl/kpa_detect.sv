// kpa_detect: the detection front end of the accelerator.
//
// AXI4-Stream video in (8-bit pixels, tuser = start of frame, tlast = end of line) ->
// kpa_video_in (frame checks) -> pyramid: level 0 is the frame, level k is kpa_downscale of
// level k-1's stream -> per level kpa_fast (7x7 window, 3x3 NMS, border drop) around a FAST-9
// score unit (kpa_fast_score; five for eight levels, see "FAST score units") ->
// per level kpa_select (candidate memory, score histogram, cut-off) -> at the end of the
// frame, the kept candidates leave on the output stream, level by level in raster order
// (the canonical order), one 64-bit record a beat, tlast on the last one, laid out as word 0
// of the HLS output record (hls/kpa_types.h) without the angle bin:
//   [15:0] x, [31:16] y (level coordinates), [39:32] level, [47:40] score, other bits 0.
//
// Run-time inputs (driven by the register file, hls/kpa_types.h Regs): level sizes
// (kpa::LevelExtent, level 0 = the frame), levels, FAST threshold, features per level
// (kpa::SplitFeatures) and the candidate memory capacity. They are registered: taken while
// the block is idle and no start of frame can be accepted, held from a start of frame until
// the block is idle again. A change holds the next start of frame for two cycles (seen, then
// taken); the pyramid taps are computed from the level sizes (kpa_resize_dda), so after a
// size change the next frame waits ~25 cycles.
//
// Throughput: one pixel a clock; the input is never stalled inside a frame. After the last
// pixel: the sequencer's lag (a cycle), a flush of FlushCycles, the 259-cycle histogram scan,
// MaxLevels cycles to sum the record count, then one cycle per EmitLanes (4) stored candidates
// of the enabled levels plus two per level while the records leave, and at least a cycle a
// record (longer when the output is back-pressured). The next start of frame waits (tready
// low) until then.
// A malformed frame (short or long line, early start of frame) sets a sticky error bit, is
// aborted and cleared (flush and scan, no output), and the block takes the next frame.
module kpa_detect #(
  parameter int unsigned MaxWidth  = 1920,
  parameter int unsigned MaxHeight = 1080,
  parameter int unsigned MaxLevels = 8,
  parameter int unsigned CandDepth = 4096,   // candidate memory entries per level
  parameter int unsigned OutDepth  = 7,      // output FIFO entries (of EmitLanes candidates)
  parameter int unsigned EmitLanes = 4,      // candidates the emitter reads a clock
  localparam int unsigned CoordWidth = 11,
  localparam int unsigned CountWidth = $clog2(CandDepth + 1),
  localparam int unsigned IdxWidth   = $clog2(CandDepth),
  localparam int unsigned RecWidth   = 2 * CoordWidth + 8,
  localparam int unsigned UsageWidth = $clog2(OutDepth + 1),
  localparam int unsigned LaneBits   = $clog2(EmitLanes),
  // The bits that index a per-level array (levels are 3 bits wide, 0..MaxLevels-1 in use).
  localparam int unsigned LvlBits    = (MaxLevels > 1) ? $clog2(MaxLevels) : 1
) (
  input  logic                             clk_i,
  input  logic                             rst_ni,
  // Video in.
  input  logic                             s_axis_tvalid_i,
  output logic                             s_axis_tready_o,
  input  logic [7:0]                       s_axis_tdata_i,
  input  logic                             s_axis_tuser_i,
  input  logic                             s_axis_tlast_i,
  // Kept candidates out.
  output logic                             m_axis_tvalid_o,
  input  logic                             m_axis_tready_i,
  output logic [63:0]                      m_axis_tdata_o,
  output logic                             m_axis_tlast_o,
  // Run-time parameters (held stable while busy).
  input  logic [3:0]                       levels_i,        // 1..MaxLevels
  input  logic [7:0]                       threshold_i,     // FAST threshold, 1..255
  input  logic [MaxLevels*CoordWidth-1:0]  level_width_i,   // level k at [11*k +: 11]
  input  logic [MaxLevels*CoordWidth-1:0]  level_height_i,
  input  logic [MaxLevels*16-1:0]          features_i,      // n_k at [16*k +: 16]
  input  logic [CountWidth-1:0]            capacity_i,      // candidates stored per level
  input  logic                             err_clear_i,
  // Status.
  output logic                             idle_o,
  output logic                             done_o,          // one pulse a completed frame
  output logic [3:0]                       err_o,           // sticky: {level, sof, long, short}
  output logic [31:0]                      drop_count_o,    // beats outside any frame
  output logic [MaxLevels-1:0]             overflow_o,      // candidate memory was full
  output logic [31:0]                      cand_dropped_o,  // candidates lost to a full memory
  output logic [MaxLevels*32-1:0]          cand_count_o,    // candidates but the dropped
  output logic [MaxLevels*CountWidth-1:0]  cand_stored_o,   // of them in the memory
  output logic [31:0]                      kept_count_o,    // records of the last frame
  output logic [MaxLevels*9-1:0]           cutoff_o,        // per level; 256: keep none
  output logic [UsageWidth-1:0]            out_fifo_max_o,  // largest output FIFO use (groups)
  output logic [MaxLevels*5-1:0]           share_max_o,     // largest share FIFO use, a level
  // Observation of the frame start, level streams and candidates (verification; no effect on
  // function). frame_start_o pulses two cycles after the start-of-frame beat entered.
  output logic                             frame_start_o,
  output logic [MaxLevels-1:0]             lvl_valid_o,
  output logic [MaxLevels*8-1:0]           lvl_pix_o,
  output logic [MaxLevels-1:0]             cand_valid_o,
  output logic [MaxLevels*RecWidth-1:0]    cand_data_o      // {score, y, x}
);

  // Longer than the pixel path: video_in (2) + level 0's input registers (2) + 7 times (input
  // registers (2) + downscaler (10)) + FAST's input register (1, levels 1 to 7) + a shared
  // unit's FIFO (ShareDepth + 1, see "FAST score units") + kpa_fast (18) + kpa_select's input
  // register (1) = 108 + ShareDepth + 1.
  localparam int unsigned ShareDepth  = 16;
  localparam int unsigned FlushCycles = 110 + ShareDepth + 1;
  localparam int unsigned FlushWidth  = $clog2(FlushCycles + 1);

  // Largest size of level k (ORB's rounding of extent / 1.2^k, plus margin).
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

  // FAST score units. Level k's pixel rate is about (1/1.44)^k of the input's, and levels
  // {2, 7}, {3, 5} and {4, 6} share a score unit (kpa_fast_score), levels 0 and 1 have one each:
  // five units for eight levels. The grouping is the one of the five-unit groupings whose
  // FIFOs are smallest in docs/sharing.md's cycle model of the level streams (a backlog of 3, 3
  // and 4 pixels for levels 5, 6 and 7 at 1920x1080, none added to the frame). In a group the
  // lower level (the primary) has priority: its pixels go into its kpa_fast as they come; the
  // other level's (the secondary's) wait in a FIFO of ShareDepth pixels and enter its kpa_fast
  // in the cycles when the primary's do not, so the two windows reach the score unit in
  // different cycles. A secondary pixel that finds its FIFO full is lost and flags the level
  // (share_lost_q), which fails the frame as a level fault (err_o[3]): never silently. The
  // register check upstream (kpa_accel: each level at most 5/6 of the one it is made from plus
  // 2 pixels, hls::RegsValid) keeps the level chain to ORB's rates.
  function automatic int unsigned share_secondary(int unsigned k);  // MaxLevels: none
    int unsigned s;
    unique case (k)
      2: s = 7;
      3: s = 5;
      4: s = 6;
      default: s = MaxLevels;
    endcase
    share_secondary = (s < MaxLevels) ? s : MaxLevels;
  endfunction
  function automatic int unsigned share_primary(int unsigned k);  // MaxLevels: k is a primary
    int unsigned p;
    unique case (k)
      7: p = 2;
      5: p = 3;
      6: p = 4;
      default: p = MaxLevels;
    endcase
    share_primary = (k < MaxLevels) ? p : MaxLevels;
  endfunction

  typedef enum logic [2:0] {
    StIdle,
    StRun,
    StFlush,
    StScan,
    StSum,
    StEmit,
    StDone
  } state_e;

  state_e state_q, state_d;
  // The frame's record count is summed one level a cycle in StSum (an eight-operand adder in
  // one cycle would set the clock), each level's count registered before its addition (see
  // sum_part_q).
  logic [2:0] sum_idx_q;

  logic       v_start, v_pix_valid, v_last, v_abort, v_short, v_long, v_sof, v_drop;
  logic       v_in_frame;
  logic [7:0] v_pix;

  // A start of frame may be accepted (registered, see "Start enable" below).
  logic       start_en_q;

  // ------------------------------------------------------------------------------------------
  // Run-time inputs, registered. The inputs are compared with cfg_q in groups of 16 bits, one
  // flip-flop a group (cfg_diff_q: the previous cycle's inputs differed from cfg_q). Each group
  // of cfg_q takes its inputs while idle, no start of frame can be accepted (start_en_q low, no
  // frame entered) and a difference of that group was seen (a group's enables come from its own
  // flag and the three idle terms, not from the OR of all the flags), and cfg_q holds them from
  // a start until the block is idle again, so a frame always runs on one configuration. A
  // difference keeps start_en_q low until the comparison finds cfg_q equal to the inputs; by
  // then the levels' taps have seen the new sizes.
  // ------------------------------------------------------------------------------------------
  localparam int unsigned CfgWidth = 4 + 8 + 2 * MaxLevels * CoordWidth + MaxLevels * 16 +
                                     CountWidth;
  localparam int unsigned CfgGroups = (CfgWidth + 15) / 16;

  logic [3:0]                      c_levels;
  logic [7:0]                      c_threshold;
  logic [MaxLevels*CoordWidth-1:0] c_width, c_height;
  logic [MaxLevels*16-1:0]         c_features;
  logic [CountWidth-1:0]           c_capacity;
  logic [16*CfgGroups-1:0]         cfg_in, cfg_q;  // the top bits beyond CfgWidth are 0
  logic [CfgGroups-1:0]            cfg_diff_q;
  logic                            cfg_stale, cfg_load_ok;

  assign cfg_in      = (16*CfgGroups)'({levels_i, threshold_i, level_width_i, level_height_i,
                                        features_i, capacity_i});
  assign cfg_stale   = |cfg_diff_q;
  assign cfg_load_ok = (state_q == StIdle) && !start_en_q && !v_in_frame;
  assign {c_levels, c_threshold, c_width, c_height, c_features, c_capacity} =
      cfg_q[CfgWidth-1:0];

  always_ff @(posedge clk_i) begin
    for (int g = 0; g < int'(CfgGroups); g++) begin
      if (cfg_load_ok && cfg_diff_q[g]) cfg_q[16*g +: 16] <= cfg_in[16*g +: 16];
    end
  end

  // Reset to "differs": the first cycles after reset take the inputs.
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      cfg_diff_q <= '1;
    end else begin
      for (int g = 0; g < int'(CfgGroups); g++) begin
        cfg_diff_q[g] <= (cfg_in[16*g +: 16] != cfg_q[16*g +: 16]);
      end
    end
  end

  // ------------------------------------------------------------------------------------------
  // Input spill register and frame checks.
  // ------------------------------------------------------------------------------------------
  logic       sp_valid, sp_ready, sp_sof, sp_eol;
  logic [7:0] sp_pix;

  kpa_spill #(.Width(10)) u_in_spill (
    .clk_i,
    .rst_ni,
    .in_valid_i (s_axis_tvalid_i),
    .in_ready_o (s_axis_tready_o),
    .in_data_i  ({s_axis_tuser_i, s_axis_tlast_i, s_axis_tdata_i}),
    .out_valid_o(sp_valid),
    .out_ready_i(sp_ready),
    .out_data_o ({sp_sof, sp_eol, sp_pix})
  );

  kpa_video_in u_video_in (
    .clk_i,
    .rst_ni,
    .width_i    (c_width[0 +: CoordWidth]),
    .height_i   (c_height[0 +: CoordWidth]),
    .enable_i   (start_en_q),
    .in_valid_i (sp_valid),
    .in_ready_o (sp_ready),
    .in_pix_i   (sp_pix),
    .in_sof_i   (sp_sof),
    .in_eol_i   (sp_eol),
    .start_o    (v_start),
    .pix_valid_o(v_pix_valid),
    .pix_o      (v_pix),
    .last_o     (v_last),
    .abort_o    (v_abort),
    .err_short_o(v_short),
    .err_long_o (v_long),
    .err_sof_o  (v_sof),
    .drop_o     (v_drop),
    .in_frame_o (v_in_frame)
  );

  // ------------------------------------------------------------------------------------------
  // Pyramid, FAST and selection, one slice a level.
  // ------------------------------------------------------------------------------------------
  logic [MaxLevels-1:0]          lvl_start;        // the frame start as level k takes it
  /* verilator lint_off UNUSEDSIGNAL */  // the last level's bits: no level below it
  logic [MaxLevels-1:0]          lvl_start0;       // its first stage (a chain down the levels)
  logic [7:0]                    lvl_threshold [MaxLevels];  // FAST's threshold copy (a chain)
  /* verilator lint_on UNUSEDSIGNAL */
  logic [MaxLevels-1:0]          lvl_valid;
  logic [7:0]                    lvl_pix [MaxLevels];
  logic [MaxLevels-1:0]          lvl_on, lvl_on_q; // level k is enabled (k < c_levels)
  logic [MaxLevels-1:0]          lvl_ready;        // the level's taps are ready (assertion)
  logic [MaxLevels-1:0]          lvl_ready_ahead;  // ... next cycle, from flip-flops
  logic                          taps_ready;
  logic [MaxLevels-1:0]          fast_complete, fast_overrun;
  /* verilator lint_off UNUSEDSIGNAL */  // read only for primaries (none below 6 levels)
  logic [MaxLevels-1:0]          fast_arrive;      // a pixel of the level arrives at FAST
  /* verilator lint_on UNUSEDSIGNAL */
  logic [MaxLevels-1:0]          share_lost;       // a secondary pixel met a full FIFO
  logic [4:0]                    share_max [MaxLevels];  // a secondary's largest FIFO use
  // Each level's score port (kpa_fast) and the scores back (the unit of its group).
  logic [MaxLevels-1:0]          sc_valid, sc_mask, t_valid;
  logic [7:0]                    sc_centre [MaxLevels];
  logic [16*8-1:0]               sc_circle [MaxLevels];
  logic [2*CoordWidth:0]         sc_tag [MaxLevels];
  logic [7:0]                    t_score [MaxLevels];
  logic [2*CoordWidth:0]         t_tag [MaxLevels];
  logic [MaxLevels-1:0]          cand_valid;
  logic [CoordWidth-1:0]         cand_x [MaxLevels];
  logic [CoordWidth-1:0]         cand_y [MaxLevels];
  logic [7:0]                    cand_score [MaxLevels];
  logic                          scan_pulse;
  logic [MaxLevels-1:0]          scan_req_q;     // scan_pulse, a flip-flop a level
  logic [MaxLevels-1:0]          scan_busy;
  logic [CountWidth-1:0]         sel_count [MaxLevels];    // stored
  logic [31:0]                   sel_counted [MaxLevels];  // stored or below the floor
  logic [31:0]                   sel_dropped [MaxLevels];
  logic [7:0]                    sel_cutoff [MaxLevels];
  logic [MaxLevels-1:0]          sel_keep_none;
  logic [CountWidth-1:0]         sel_kept [MaxLevels];
  logic [MaxLevels-1:0]          sel_rd_en;
  logic [CountWidth-1:0]         em_idx_q;  // a multiple of EmitLanes; may reach CandDepth
  logic [CountWidth-1:0]         em_idx_next_q;  // em_idx_q + EmitLanes (a_em_idx_next)
  logic [EmitLanes*RecWidth-1:0] sel_rd_data [MaxLevels];

  assign frame_start_o = v_start;

  for (genvar k = 0; k < MaxLevels; k++) begin : g_level
    localparam int unsigned LvlWidth  = level_max(MaxWidth, k);

    // The level's input registers, two stages: its frame start and its pixels, from
    // kpa_video_in (level 0) or from level k-1. The level slices lie apart on the chip, and
    // kpa_video_in lies by the input: the routes to a level's trigger comparison and tap step
    // (kpa_resize_dda advance, a fan-out of some 90), to its FAST unit's pixel counter and
    // window enables, set the clock when they have logic on them, and one stage still left a
    // 5.6 ns route from the start flip-flop to the logic of a far level's pixel counter. The
    // first stage (start0_q, in_valid0_q, in_pix0_q) may sit by the source, the second by the
    // loads. The enabled-level flag (lvl_on_q, beside the sequencer) reaches a level only
    // through these flip-flops' inputs.
    //
    // The frame start (v_start, some 500 loads over all levels) goes down the levels as a shift
    // chain: level 0's start0_q takes v_start (and is the sequencer's start, seq_start), level k's
    // takes level k-1's start0_q, and start_q is start0_q a cycle later. So level k starts k + 2
    // cycles after v_start, before its first pixel (a_lvl_wait; a downscaler gives none before its
    // second input row). The flip-flops must differ in their inputs: Yosys merges flip-flops of
    // one input, clock and reset (opt_merge; (* keep *) on the signals did not stop it in a trial
    // with Yosys 0.70), so a copy of v_start a level is one flip-flop driving every level's loads,
    // which no placement puts near all of them. start_q of level k and start0_q of level k+1 are
    // one flip-flop: the chain has a flip-flop a level, and a pure route between neighbours.
    logic       start0_q, start_q;
    logic       in_start;
    logic       fast_valid;  // FAST's pixels (below: a register after a downscaler)
    logic [7:0] fast_pix;
    logic       in_valid, in_valid0_q, in_valid_q;
    logic [7:0] in_pix, in_pix0_q, in_pix_q;

    // FAST's threshold goes down the levels as a chain too: level k's score unit registers
    // level k-1's copy (kpa_fast's threshold_o), so that the copies differ in their inputs and
    // stay apart (copies of c_threshold were one flip-flop after Yosys's merge, see above);
    // level k's copy is c_threshold k + 1 cycles later, long before a frame's first score
    // (a_threshold in kpa_fast_score: the threshold changes only between frames).
    logic [7:0] lvl_threshold_in;

    if (k == 0) begin : g_in_frame
      assign in_start         = v_start;
      assign in_valid         = v_pix_valid;
      assign in_pix           = v_pix;
      assign lvl_threshold_in = c_threshold;
    end else begin : g_in_level
      assign in_start         = lvl_start0[k-1];
      assign in_valid         = lvl_valid[k-1] && lvl_on_q[k];
      assign in_pix           = lvl_pix[k-1];
      assign lvl_threshold_in = lvl_threshold[k-1];
    end

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        start0_q    <= 1'b0;
        start_q     <= 1'b0;
        in_valid0_q <= 1'b0;
        in_valid_q  <= 1'b0;
      end else begin
        start0_q    <= in_start;
        start_q     <= start0_q;
        in_valid0_q <= in_valid;
        in_valid_q  <= in_valid0_q;
      end
    end

    always_ff @(posedge clk_i) begin
      in_pix0_q <= in_pix;
      in_pix_q  <= in_pix0_q;
    end

    assign lvl_start0[k] = start0_q;
    assign lvl_start[k]  = start_q;

`ifndef SYNTHESIS
    // No pixel comes with the level's start (the downscaler and FAST would drop it).
    a_lvl_start: assert property (@(posedge clk_i) disable iff (!rst_ni)
        start_q |-> !in_valid_q);
    // Nor between the frame start and the level's (the chain's k + 2 cycles).
    logic lvl_wait_q;
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) lvl_wait_q <= 1'b0;
      else if (v_start) lvl_wait_q <= 1'b1;
      else if (start_q) lvl_wait_q <= 1'b0;
    end
    a_lvl_wait: assert property (@(posedge clk_i) disable iff (!rst_ni)
        lvl_wait_q |-> !in_valid_q);
`endif

    if (k > 0) begin : g_down
      // dn_start_q is the downscaler's start, which a disabled level does not take (its sizes
      // may be anything): the level's first input stage, gated.
      logic dn_start_q;

      always_ff @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) dn_start_q <= 1'b0;
        else dn_start_q <= start0_q && lvl_on_q[k];
      end

      kpa_downscale #(.MaxDstWidth(LvlWidth)) u_down (
        .clk_i,
        .rst_ni,
        .src_width_i  (c_width[CoordWidth*(k-1) +: CoordWidth]),
        .src_height_i (c_height[CoordWidth*(k-1) +: CoordWidth]),
        .dst_width_i  (c_width[CoordWidth*k +: CoordWidth]),
        .dst_height_i (c_height[CoordWidth*k +: CoordWidth]),
        .ready_o      (lvl_ready[k]),
        .ready_ahead_o(lvl_ready_ahead[k]),
        .start_i      (dn_start_q),
        .in_valid_i   (in_valid_q),
        .in_pix_i     (in_pix_q),
        .out_valid_o  (lvl_valid[k]),
        .out_pix_o    (lvl_pix[k])
      );

`ifndef SYNTHESIS
      a_dn_start: assert property (@(posedge clk_i) disable iff (!rst_ni)
          dn_start_q == (start_q && lvl_on_q[k]));
`endif

      // FAST's pixels, a register after the downscaler's output register. The downscaler lies
      // by its line RAM and multipliers, the FAST unit by its own line RAMs, and the output
      // valid also feeds the next level and the memory writer: a flip-flop of the downscaler,
      // two LUTs beside it and a 5.0 ns route into the enable of FAST's row counter set the
      // clock (on the ECP5, 9.5 ns at level 7). FAST takes the pixels a cycle later than the
      // next level and the writer do. No other flip-flop takes lvl_valid / lvl_pix alone (the
      // memory writer's packer takes them with enables of its own), so
      // Yosys has nothing to merge these with (see start0_q; (* keep *) on an always_ff does
      // not stop that merge either: a trial with Yosys 0.70 on two such registers gave one).
      logic       fast_valid_q;
      logic [7:0] fast_pix_q;

      always_ff @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) fast_valid_q <= 1'b0;
        else fast_valid_q <= lvl_valid[k];
      end

      always_ff @(posedge clk_i) begin
        fast_pix_q <= lvl_pix[k];
      end

      assign fast_valid = fast_valid_q;
      assign fast_pix   = fast_pix_q;
    end else begin : g_frame
      assign lvl_valid[k]       = in_valid_q;
      assign lvl_pix[k]         = in_pix_q;
      assign lvl_ready[k]       = 1'b1;
      assign lvl_ready_ahead[k] = 1'b1;
      assign fast_valid         = in_valid_q;
      assign fast_pix           = in_pix_q;
    end

    // A secondary level's pixels wait in its FIFO for the cycles without a pixel of its
    // group's primary (whose pixels go in at once); the others go in as they come.
    logic       take_valid;
    logic [7:0] take_pix;

    if (share_primary(k) != MaxLevels) begin : g_secondary
      localparam int unsigned P = share_primary(k);
      logic       q_valid, q_room, lost_q;
      logic [4:0] q_usage, q_max_q;

      kpa_fifo #(.Width(8), .Depth(ShareDepth)) u_share_fifo (
        .clk_i,
        .rst_ni,
        .in_valid_i (fast_valid),
        .in_ready_o (q_room),
        .in_data_i  (fast_pix),
        .out_valid_o(q_valid),
        .out_ready_i(!fast_arrive[P]),
        .out_data_o (take_pix),
        .usage_o    (q_usage)
      );

      // A primary has no FIFO: its pixels enter its kpa_fast as they arrive.
      assign take_valid = q_valid && !fast_arrive[P];

      // The loss flag and the largest use, from the level's start (no pixel is queued then:
      // the level before was complete, asserted below).
      always_ff @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          lost_q  <= 1'b0;
          q_max_q <= '0;
        end else if (lvl_start[k]) begin
          lost_q  <= 1'b0;
          q_max_q <= '0;
        end else begin
          if (fast_valid && !q_room) lost_q <= 1'b1;
          if (q_usage > q_max_q) q_max_q <= q_usage;
        end
      end

      assign share_lost[k] = lost_q;
      assign share_max[k]  = q_max_q;

`ifndef SYNTHESIS
      // The FIFO always has room (the cycle model's backlog is far below ShareDepth); the
      // loss flag is what the hardware has when it has not.
      a_share_room: assert property (@(posedge clk_i) disable iff (!rst_ni)
          fast_valid |-> q_room);
      a_share_empty_at_start: assert property (@(posedge clk_i) disable iff (!rst_ni)
          lvl_start[k] |-> !q_valid);
`endif
    end else begin : g_direct
      assign take_valid    = fast_valid;
      assign take_pix      = fast_pix;
      assign share_lost[k] = 1'b0;
      assign share_max[k]  = '0;
    end

    assign fast_arrive[k] = fast_valid;

    kpa_fast #(.MaxWidth(LvlWidth)) u_fast (
      .clk_i,
      .rst_ni,
      .width_i     (c_width[CoordWidth*k +: CoordWidth]),
      .height_i    (c_height[CoordWidth*k +: CoordWidth]),
      .start_i     (lvl_start[k]),
      .in_valid_i  (take_valid),
      .in_pix_i    (take_pix),
      .sc_valid_o  (sc_valid[k]),
      .sc_centre_o (sc_centre[k]),
      .sc_circle_o (sc_circle[k]),
      .sc_mask_o   (sc_mask[k]),
      .sc_tag_o    (sc_tag[k]),
      .t_valid_i   (t_valid[k]),
      .t_score_i   (t_score[k]),
      .t_tag_i     (t_tag[k]),
      .cand_valid_o(cand_valid[k]),
      .cand_x_o    (cand_x[k]),
      .cand_y_o    (cand_y[k]),
      .cand_score_o(cand_score[k]),
      .complete_o  (fast_complete[k]),
      .overrun_o   (fast_overrun[k])
    );

    // The score unit of a primary or unshared level (FAST's threshold chain: the unit's copy is
    // level k's); a secondary level's link of the chain is a register.
    if (share_primary(k) == MaxLevels) begin : g_unit
      localparam int unsigned S = share_secondary(k);
      if (S != MaxLevels) begin : g_shared
        // The two levels' windows never come in one cycle (the FIFO's pop above); the tag's top
        // bit says whose window it is.
        logic                  u_valid, u_mask, o_valid, o_sec;
        logic [7:0]            u_centre, o_score;
        logic [16*8-1:0]       u_circle;
        logic [2*CoordWidth:0] u_tag, o_tag;

        assign u_valid  = sc_valid[k] || sc_valid[S];
        assign u_mask   = sc_valid[S] ? sc_mask[S] : sc_mask[k];
        assign u_centre = sc_valid[S] ? sc_centre[S] : sc_centre[k];
        assign u_circle = sc_valid[S] ? sc_circle[S] : sc_circle[k];
        assign u_tag    = sc_valid[S] ? sc_tag[S] : sc_tag[k];

        kpa_fast_score #(.TagWidth(2 * CoordWidth + 2)) u_score (
          .clk_i,
          .rst_ni,
          .in_valid_i (u_valid),
          .in_centre_i(u_centre),
          .in_circle_i(u_circle),
          .in_mask_i  (u_mask),
          .in_tag_i   ({sc_valid[S], u_tag}),
          .threshold_i(lvl_threshold_in),
          .threshold_o(lvl_threshold[k]),
          .out_valid_o(o_valid),
          .out_score_o(o_score),
          .out_tag_o  ({o_sec, o_tag})
        );

        assign t_valid[k] = o_valid && !o_sec;
        assign t_valid[S] = o_valid && o_sec;
        assign t_score[k] = o_score;
        assign t_score[S] = o_score;
        assign t_tag[k]   = o_tag;
        assign t_tag[S]   = o_tag;

`ifndef SYNTHESIS
        a_share_one: assert property (@(posedge clk_i) disable iff (!rst_ni)
            !(sc_valid[k] && sc_valid[S]));
`endif
      end else begin : g_alone
        kpa_fast_score #(.TagWidth(2 * CoordWidth + 1)) u_score (
          .clk_i,
          .rst_ni,
          .in_valid_i (sc_valid[k]),
          .in_centre_i(sc_centre[k]),
          .in_circle_i(sc_circle[k]),
          .in_mask_i  (sc_mask[k]),
          .in_tag_i   (sc_tag[k]),
          .threshold_i(lvl_threshold_in),
          .threshold_o(lvl_threshold[k]),
          .out_valid_o(t_valid[k]),
          .out_score_o(t_score[k]),
          .out_tag_o  (t_tag[k])
        );
      end
    end else begin : g_thr_link
      logic [7:0] thr_q;
      always_ff @(posedge clk_i) thr_q <= lvl_threshold_in;
      assign lvl_threshold[k] = thr_q;
    end

    kpa_select #(.CandDepth(CandDepth), .Lanes(EmitLanes)) u_select (
      .clk_i,
      .rst_ni,
      .capacity_i  (c_capacity),
      .features_i  (c_features[16*k +: 16]),
      .start_i     (lvl_start[k]),
      .cand_valid_i(cand_valid[k]),
      .cand_x_i    (cand_x[k]),
      .cand_y_i    (cand_y[k]),
      .cand_score_i(cand_score[k]),
      .scan_i      (scan_req_q[k]),
      .scan_busy_o (scan_busy[k]),
      .count_o     (sel_count[k]),
      .counted_o   (sel_counted[k]),
      .overflow_o  (overflow_o[k]),
      .dropped_o   (sel_dropped[k]),
      .cutoff_o    (sel_cutoff[k]),
      .keep_none_o (sel_keep_none[k]),
      .kept_o      (sel_kept[k]),
      .rd_en_i     (sel_rd_en[k]),
      .rd_idx_i    (em_idx_q[IdxWidth-1:LaneBits]),
      .rd_data_o   (sel_rd_data[k])
    );

`ifndef SYNTHESIS
    // Only an enabled level has pixels (level 0 always is; the others' inputs are gated at
    // their input registers), so its FAST unit takes them without lvl_on_q.
    a_lvl_valid_on: assert property (@(posedge clk_i) disable iff (!rst_ni)
        lvl_valid[k] |-> lvl_on_q[k]);
`endif

    assign lvl_valid_o[k]                      = lvl_valid[k];
    assign lvl_pix_o[8*k +: 8]                 = lvl_pix[k];
    assign cand_valid_o[k]                     = cand_valid[k];
    assign share_max_o[5*k +: 5]               = share_max[k];
    assign cand_data_o[RecWidth*k +: RecWidth] = {cand_score[k], cand_y[k], cand_x[k]};
    assign cand_count_o[32*k +: 32] = sel_counted[k];
    assign cand_stored_o[CountWidth*k +: CountWidth] = sel_count[k];
    assign cutoff_o[9*k +: 9] = sel_keep_none[k] ? 9'd256 : {1'b0, sel_cutoff[k]};
  end

  // The enabled levels as flip-flops, which the level slices, the start enable and the level
  // check read instead of a comparison with c_levels. They follow cfg_q a cycle late: cfg_q
  // changes only while no start of frame can be accepted, and start_en_q rises at least two
  // cycles after (asserted: a_lvl_on).
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) lvl_on_q <= '0;
    else lvl_on_q <= lvl_on;
  end
  for (genvar k = 0; k < MaxLevels; k++) begin : g_lvl_on
    assign lvl_on[k] = (4'(k) < c_levels);
  end

  assign taps_ready = &(lvl_ready | ~lvl_on_q);

  // The levels' tap readiness for the start enable, in two register stages: each level's
  // ready_ahead (lvl_ahead_q, which may sit by its downscaler), then their AND over the enabled
  // levels (taps_ok_q, by the sequencer). The downscalers lie apart on the chip, and with the
  // AND and the start enable's terms in one cycle the route from a far level's set-up phase to
  // start_en_q set the clock. taps_ok_q in cycle t is the levels' readiness of cycle t-1 (a
  // level's ready_ahead of t-2), which still holds in cycle t+1, when a start may come, unless
  // cfg_q changed in cycle t-2, t-1, t or t+1: a change in t-2 makes a ready_ahead of t-2 wrong
  // (kpa_resize_dda sees a change a cycle late), one in t-1 or t may lower a readiness or change
  // the enabled levels by t+1, and one in t+1 comes from a load decided in t. cfg_q changes in
  // cycle e only with cfg_stale high in cycles e-1 and e, so the start enable waits for
  // cfg_stale to be low in cycles t-2, t-1 and t (stale_hist_q, cfg_stale). A frame on the
  // configuration of the frame before starts as early as before; after a change, two cycles
  // later (asserted: a_taps_at_start).
  logic [MaxLevels-1:0] lvl_ahead_q;
  logic                 taps_ok_q;
  logic [1:0]           stale_hist_q;  // cfg_stale of the cycle before (bit 0) and the one before
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      lvl_ahead_q  <= '0;
      taps_ok_q    <= 1'b0;
      stale_hist_q <= '1;
    end else begin
      lvl_ahead_q  <= lvl_ready_ahead;
      taps_ok_q    <= &(lvl_ahead_q | ~lvl_on_q);
      stale_hist_q <= {stale_hist_q[0], cfg_stale};
    end
  end

  always_comb begin
    cand_dropped_o = '0;
    for (int k = 0; k < MaxLevels; k++) cand_dropped_o = cand_dropped_o + sel_dropped[k];
  end

  // ------------------------------------------------------------------------------------------
  // Frame sequencing.
  // ------------------------------------------------------------------------------------------
  logic [FlushWidth-1:0] flush_q;
  logic                  flush_end_q;  // flush_q == FlushCycles in StFlush, set a cycle ahead
  logic                  flush_pre_q;  // flush_q == FlushCycles - 1 in StFlush, likewise
  logic                  good_q;       // the frame in flight was well formed
  logic                  scan_wait_q;  // scan requested, busy not yet seen
  logic                  em_done;
  logic                  levels_ok, levels_ok_q;

  // Every enabled level received exactly its programmed size (pyramid tables and sizes agree)
  // and lost no pixel to a full share FIFO, registered: it is read as the flush ends, long after the last pixel reached every level
  // (asserted: a_levels_ok).
  assign levels_ok = &((fast_complete & ~fast_overrun & ~share_lost) | ~lvl_on_q);
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) levels_ok_q <= 1'b0;
    else levels_ok_q <= levels_ok;
  end

  // No level's scan busy, registered: the eight flags come from selects far apart on the chip,
  // so their AND is not followed by the state logic in the same cycle. The level's busy rises
  // the cycle after scan_pulse, which scan_wait_q covers, so scan_idle_q sees it from the second
  // cycle of StScan on; the scan is seen done a cycle after the flags fall (asserted:
  // a_scan_idle).
  logic scan_idle_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) scan_idle_q <= 1'b1;
    else scan_idle_q <= (scan_busy == '0);
  end

  // The scan request is the flush's end flip-flop itself, which is high only in StFlush's last
  // cycle (asserted: a_flush_end). The eight selects, far apart on the chip, each take it from
  // a flip-flop of their own, scan_req_q[k], set from flush_pre_q a cycle ahead (asserted equal
  // to scan_pulse: a_scan_req), so that the one net from the sequencer reaches eight
  // flip-flops, not the scan logic of eight levels. Its term !scan_busy[k] is always true there
  // (no scan is running in StFlush, asserted: a_scan_req) and keeps the eight flip-flops apart
  // in synthesis.
  assign scan_pulse = flush_end_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) scan_req_q <= '0;
    else scan_req_q <= {MaxLevels{flush_pre_q}} & ~scan_busy;
  end

  // The sequencer's frame events, kpa_video_in's a cycle later. kpa_video_in lies by the input
  // and its output flip-flops drive the levels too; with the state logic on the route from
  // them, that route and three or four LUTs into state_q and good_q set the clock (on the
  // ECP5, 8.7 to 9.2 ns). From flip-flops a cycle later the route has no logic on it. The
  // start a cycle later is level 0's start0_q (lvl_start0[0]), the first link of the levels'
  // start chain: a copy of it would take the same input and Yosys would merge the two (see
  // start0_q). The sequencer lags the stream by a cycle: it leaves StIdle the cycle after
  // v_start (idle_o covers that cycle with seq_start) and enters StFlush the cycle after
  // v_last, which lengthens the flush by a cycle after the last pixel.
  logic seq_start, seq_last_q, seq_abort_q;

  assign seq_start = lvl_start0[0];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      seq_last_q  <= 1'b0;
      seq_abort_q <= 1'b0;
    end else begin
      seq_last_q  <= v_last;
      seq_abort_q <= v_abort;
    end
  end

  always_comb begin
    state_d    = state_q;
    unique case (state_q)
      StIdle:  if (seq_start) state_d = StRun;
      StRun:   if (seq_last_q || seq_abort_q) state_d = StFlush;
      StFlush: if (flush_end_q) state_d = StScan;
      StScan:  if (!scan_wait_q && scan_idle_q) state_d = good_q ? StSum : StIdle;
      StSum:   if (sum_idx_q == 3'(MaxLevels - 1)) state_d = StEmit;
      StEmit:  if (em_done) state_d = StDone;
      StDone:  state_d = StIdle;
      default: state_d = StIdle;
    endcase
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q     <= StIdle;
      flush_q     <= '0;
      flush_end_q <= 1'b0;
      flush_pre_q <= 1'b0;
      good_q      <= 1'b0;
      scan_wait_q <= 1'b0;
    end else begin
      state_q     <= state_d;
      scan_wait_q <= scan_pulse;
      if (state_q != StFlush) flush_q <= '0;
      else flush_q <= flush_q + 1'b1;
      flush_end_q <= (state_q == StFlush) && (flush_q == FlushWidth'(FlushCycles - 1));
      flush_pre_q <= (state_q == StFlush) && (flush_q == FlushWidth'(FlushCycles - 2));
      if (seq_start) good_q <= 1'b1;
      if (seq_abort_q) good_q <= 1'b0;
      if (state_q == StFlush && state_d == StScan && !levels_ok_q) good_q <= 1'b0;
    end
  end

  // Start enable: a start of frame may be accepted in the next cycle when the block has been
  // idle for a cycle and stays idle, the last comparison found cfg_q equal to the inputs (so
  // cfg_q did not change in this cycle and is not taken in it), and every enabled level's taps
  // will be ready. From flip-flops, so that the input handshake (kpa_video_in's ready, the
  // spill's output) does not wait for the readiness of all levels. The idle cycle first lets
  // the comparison see inputs changed as the block became idle; a start comes two cycles later
  // after the block becomes idle than with a combinational enable.
  logic idle_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      start_en_q <= 1'b0;
      idle_q     <= 1'b0;
    end else begin
      start_en_q <= (state_q == StIdle) && idle_q && !v_start && !seq_start && !cfg_stale &&
                    (stale_hist_q == '0) && taps_ok_q;
      idle_q     <= (state_q == StIdle);
    end
  end

  // Sticky errors.
  logic [3:0]  err_q;
  logic [31:0] drop_count_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      err_q        <= '0;
      drop_count_q <= '0;
    end else begin
      if (err_clear_i) begin
        err_q        <= '0;
        drop_count_q <= '0;
      end
      if (v_short) err_q[0] <= 1'b1;
      if (v_long) err_q[1] <= 1'b1;
      if (v_sof) err_q[2] <= 1'b1;
      if (state_q == StFlush && state_d == StScan && good_q && !levels_ok_q) err_q[3] <= 1'b1;
      if (v_drop) drop_count_q <= drop_count_q + 1'b1;
    end
  end

  assign err_o        = err_q;
  assign drop_count_o = drop_count_q;
  assign idle_o       = (state_q == StIdle) && !seq_start;
  assign done_o       = (state_q == StDone);

  // ------------------------------------------------------------------------------------------
  // Emitter: reads each enabled level's candidate memory in order, EmitLanes candidates a read,
  // and pushes the groups with a kept record into the output FIFO, with credit so that the
  // FIFO never overflows; the records leave it one a beat.
  // ------------------------------------------------------------------------------------------
  logic [2:0]            em_lvl_q;
  logic                  em_end_q;      // all levels read
  logic [CountWidth-1:0] em_lvl_count;  // sel_count[em_lvl_q]: the level being read
  logic [CountWidth-1:0] em_cnt_q;      // em_lvl_count, registered
  logic                  em_cnt_ok_q;   // em_cnt_q belongs to em_lvl_q
  logic                  em_more_q;     // candidates left to read on this level, registered
  logic                  em_switch;     // this level is read: go to the next or end
  logic                  em_issue;
  logic [EmitLanes-1:0]  em_mask;       // the lanes of this read inside the stored candidates
  logic [MaxLevels-1:0]  em_rd_on_q;    // level k's memory reads every cycle (see below)
  logic                  rd_valid_q;    // a candidate memory returns a group
  logic [2:0]            rd_lvl_q;
  logic [EmitLanes-1:0]  rd_mask_q;
  logic                  rd2_valid_q;   // sel_rd_data[rd2_lvl_q] holds that group
  logic [2:0]            rd2_lvl_q;
  logic [EmitLanes-1:0]  rd2_mask_q;
  logic [MaxLevels-1:0]  rd2_on_q;      // rd2_lvl_q one-hot, a flip-flop a level
  logic                  rd3_valid_q;   // lv_rec_q[rd3_lvl_q] holds that group, the others 0
  logic [2:0]            rd3_lvl_q;
  logic [EmitLanes-1:0]  rd3_mask_q;
  logic [EmitLanes*RecWidth-1:0] lv_rec_q [MaxLevels];
  logic [EmitLanes*RecWidth-1:0] lv_or;
  logic                  rec_valid_q;   // rec_q holds that group, registered
  logic [2:0]            rec_lvl_q;
  logic [EmitLanes-1:0]  rec_mask_q;
  logic [EmitLanes*RecWidth-1:0] rec_q;
  logic [7:0]            rec_cutoff_q;  // cut-off and keep-none of rec_lvl_q
  logic                  rec_none_q;
  logic [UsageWidth-1:0] fifo_usage;
  logic [31:0]           total_kept_q;
  logic [31:0]           pushed_q;      // records that left
  logic [31:0]           pushed1_q;     // pushed_q + 1
  logic [EmitLanes-1:0]  pass;          // the lanes of rec_q that pass their level's cut-off
  logic                  push_q;        // one did: push_data_q enters the FIFO
  logic                  drop_q;        // none of the group of rec_q a cycle before did
  logic                  push_ready;
  logic [3 + EmitLanes + EmitLanes*RecWidth-1:0] push_data_q;  // {level, pass, rec_q}
  logic                  fifo_max_en;
  logic [UsageWidth-1:0] fifo_max_q;

  // Five groups may be in flight between the read and the FIFO (rd_valid_q, rd2_valid_q,
  // rd3_valid_q, rec_valid_q, and push_q or drop_q): each level's memory has its output
  // register (kpa_select's OutReg, read latency 2), then a register of its own, lv_rec_q[k],
  // which holds the group of the level being read and 0 for the others (the select is a
  // flip-flop a level, rd2_on_q[k], so lv_rec_q can sit between its memory and the others);
  // rec_q takes the OR of the eight. So neither a block-RAM output nor a level multiplexer is
  // in series with the route across the chip, and no block-RAM output travels to the FIFO in
  // one cycle. The cut-off test is registered (push_q, drop_q) before the FIFO's write and the
  // credit, which are far from it on the chip. A group none of whose records pass is not
  // pushed. With the sink always ready and at most one record of a group kept, the FIFO holds
  // one group, so OutDepth 7 keeps a read every cycle. The credit is one counter, em_free_q =
  // OutDepth - FIFO usage - groups in flight: a read takes a place, a group leaving the FIFO
  // (after its last kept record) or dropped gives it back.
  //
  // The read decision starts at flip-flops: em_more_q is em_cnt_ok_q && em_idx_q < em_cnt_q,
  // computed a cycle ahead (on a read from em_idx_next_q, em_idx_q + EmitLanes kept beside it;
  // from sel_count != 0 in the cycle after a level change, when the index is 0). The memories
  // are far apart on the chip, so their read enables are flip-flops too: em_rd_on_q[k] holds
  // level k's memory reading on every cycle while the emitter is on level k (from StSum for
  // level 0), and a read only takes the output of the cycles it issued. The other reads are
  // of no effect (the address wraps: CandDepth is a power of two); em_issue implies
  // em_rd_on_q[em_lvl_q] (asserted). Lane j of a read is candidate em_idx_q + j, which is
  // em_idx_q | j (em_idx_q is a multiple of EmitLanes): the lanes at or above the level's count
  // are masked off, here and not in the read decision.
  assign em_lvl_count = sel_count[LvlBits'(em_lvl_q)];
  logic [UsageWidth-1:0] em_free_q;
  logic                  em_pop, em_drop;  // a group leaves the FIFO; one is dropped
  logic                  out_fire;         // a record leaves
  assign em_drop   = drop_q;
  assign em_issue  = (state_q == StEmit) && !em_end_q && em_more_q && (em_free_q != '0);
  assign em_switch = (state_q == StEmit) && !em_end_q && em_cnt_ok_q && !em_more_q;
  for (genvar j = 0; j < EmitLanes; j++) begin : g_em_mask
    assign em_mask[j] = ((em_idx_q | CountWidth'(j)) < em_cnt_q);
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) em_free_q <= UsageWidth'(OutDepth);
    else em_free_q <= em_free_q - UsageWidth'(em_issue) + UsageWidth'(em_pop) +
                      UsageWidth'(em_drop);
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      em_more_q  <= 1'b0;
      em_rd_on_q <= '0;
    end else begin
      if (state_q == StScan || em_switch) em_more_q <= 1'b0;
      else if (!em_cnt_ok_q) em_more_q <= (em_lvl_count != '0);
      else if (em_issue) em_more_q <= (em_idx_next_q < em_cnt_q);
      for (int k = 0; k < MaxLevels; k++) begin
        em_rd_on_q[k] <= (state_q == StSum || state_q == StEmit) && !em_end_q &&
                         (em_lvl_q == 3'(k));
      end
    end
  end
  assign sel_rd_en = em_rd_on_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      em_lvl_q      <= '0;
      em_idx_q      <= '0;
      em_idx_next_q <= CountWidth'(EmitLanes);
      em_end_q      <= 1'b0;
      em_cnt_ok_q   <= 1'b0;
      rd_valid_q    <= 1'b0;
      rd_lvl_q      <= '0;
      rd_mask_q     <= '0;
      rd2_valid_q   <= 1'b0;
      rd2_lvl_q     <= '0;
      rd2_mask_q    <= '0;
      rd3_valid_q   <= 1'b0;
      rd3_lvl_q     <= '0;
      rd3_mask_q    <= '0;
      rec_valid_q   <= 1'b0;
      rec_lvl_q     <= '0;
      rec_mask_q    <= '0;
      pushed_q      <= '0;
      pushed1_q     <= 32'd1;
      sum_idx_q     <= '0;
    end else begin
      rd_valid_q  <= em_issue;
      rd_lvl_q    <= em_lvl_q;
      rd_mask_q   <= em_mask;
      rd2_valid_q <= rd_valid_q;
      rd2_lvl_q   <= rd_lvl_q;
      rd2_mask_q  <= rd_mask_q;
      rd3_valid_q <= rd2_valid_q;
      rd3_lvl_q   <= rd2_lvl_q;
      rd3_mask_q  <= rd2_mask_q;
      rec_valid_q <= rd3_valid_q;
      rec_lvl_q   <= rd3_lvl_q;
      rec_mask_q  <= rd3_mask_q;
      em_cnt_ok_q <= 1'b1;
      if (state_q == StScan) begin
        em_lvl_q      <= '0;
        em_idx_q      <= '0;
        em_idx_next_q <= CountWidth'(EmitLanes);
        em_end_q      <= 1'b0;
        em_cnt_ok_q   <= 1'b0;
        pushed_q      <= '0;
        pushed1_q     <= 32'd1;
        sum_idx_q     <= '0;
      end else if (state_q == StSum) begin
        sum_idx_q <= sum_idx_q + 1'b1;
      end else if (state_q == StEmit) begin
        if (em_issue) begin
          em_idx_q      <= em_idx_q + CountWidth'(EmitLanes);
          em_idx_next_q <= em_idx_next_q + CountWidth'(EmitLanes);
        end else if (em_switch) begin
          em_idx_q      <= '0;
          em_idx_next_q <= CountWidth'(EmitLanes);
          if ({1'b0, em_lvl_q} == c_levels - 1'b1) begin
            em_end_q <= 1'b1;
          end else begin
            em_lvl_q    <= em_lvl_q + 1'b1;
            em_cnt_ok_q <= 1'b0;
          end
        end
        if (out_fire) begin
          pushed_q  <= pushed_q + 1'b1;
          pushed1_q <= pushed1_q + 1'b1;
        end
      end
    end
  end

  // The kept count: in StSum, level sum_idx_q's count is taken in three registered steps, so
  // that no multiplexer spans the chip. sum_on_q[k] marks level k's cycle, a cycle late (a
  // flip-flop a level, which the placer may put by that level's select); sum_part_q[k] is
  // level k's count in the cycle after (zero for a level off, and outside its cycle), from that
  // level's flip-flops alone; sum_kept_q is the OR of the eight parts (at most one non-zero),
  // added to total_kept_q in the next cycle, so that the OR and the 32-bit carry chain are
  // apart. The last level is in total_kept_q from StEmit's fourth cycle, before any record
  // leaves (the first push comes five cycles after the first read, which is in StEmit's first
  // cycle at the earliest; asserted: a_sum_done).
  logic [MaxLevels-1:0]  sum_on_q;
  logic [CountWidth-1:0] sum_part_q [MaxLevels];
  logic [CountWidth-1:0] sum_or;
  logic [CountWidth-1:0] sum_kept_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      sum_on_q <= '0;
      for (int k = 0; k < MaxLevels; k++) sum_part_q[k] <= '0;
    end else begin
      for (int k = 0; k < MaxLevels; k++) begin
        sum_on_q[k]   <= (state_q == StSum) && (sum_idx_q == 3'(k)) && lvl_on_q[k];
        sum_part_q[k] <= sum_on_q[k] ? sel_kept[k] : '0;
      end
    end
  end

  always_comb begin
    sum_or = '0;
    for (int k = 0; k < MaxLevels; k++) sum_or |= sum_part_q[k];
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      sum_kept_q   <= '0;
      total_kept_q <= '0;
    end else if (state_q == StScan) begin
      sum_kept_q   <= '0;
      total_kept_q <= '0;
    end else begin
      sum_kept_q   <= sum_or;
      total_kept_q <= total_kept_q + 32'(sum_kept_q);
    end
  end

  always_ff @(posedge clk_i) begin
    for (int k = 0; k < MaxLevels; k++) begin
      rd2_on_q[k] <= (rd_lvl_q == 3'(k));
      lv_rec_q[k] <= rd2_on_q[k] ? sel_rd_data[k] : '0;
    end
  end

  always_comb begin
    lv_or = '0;
    for (int k = 0; k < MaxLevels; k++) lv_or |= lv_rec_q[k];
  end

  always_ff @(posedge clk_i) begin
    em_cnt_q     <= em_lvl_count;
    rec_q        <= lv_or;
    rec_cutoff_q <= sel_cutoff[LvlBits'(rd3_lvl_q)];
    rec_none_q   <= sel_keep_none[LvlBits'(rd3_lvl_q)];
  end

  for (genvar j = 0; j < EmitLanes; j++) begin : g_pass
    assign pass[j] = rec_valid_q && rec_mask_q[j] && !rec_none_q &&
                     (rec_q[RecWidth*j + 2*CoordWidth +: 8] >= rec_cutoff_q);
  end
  assign em_done = em_end_q && !rd_valid_q && !rd2_valid_q && !rd3_valid_q && !rec_valid_q &&
                   !push_q && !drop_q && (fifo_usage == '0);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      push_q <= 1'b0;
      drop_q <= 1'b0;
    end else begin
      push_q <= (pass != '0);
      drop_q <= rec_valid_q && (pass == '0);
    end
  end

  always_ff @(posedge clk_i) push_data_q <= {rec_lvl_q, pass, rec_q};

  // The FIFO of groups, and the records out of its head in lane order: sent_q marks the lanes
  // of the head already sent, the lowest lane kept and not sent goes out, and the head leaves
  // with its last kept record. tlast: the record that brings the count to the frame's kept
  // count (total_kept_q is complete before the first group enters, a_sum_done).
  logic                          head_valid;
  logic [2:0]                    head_lvl;
  logic [EmitLanes-1:0]          head_pass, head_left, sent_q;
  logic [EmitLanes*RecWidth-1:0] head_rec;
  logic [LaneBits-1:0]           out_lane;
  logic [RecWidth-1:0]           out_rec;

  kpa_fifo #(.Width(3 + EmitLanes + EmitLanes * RecWidth), .Depth(OutDepth), .CreditOnly(1'b1))
  u_out_fifo (
    .clk_i,
    .rst_ni,
    .in_valid_i (push_q),
    .in_ready_o (push_ready),
    .in_data_i  (push_data_q),
    .out_valid_o(head_valid),
    .out_ready_i(em_pop),
    .out_data_o ({head_lvl, head_pass, head_rec}),
    .usage_o    (fifo_usage)
  );

  assign head_left = head_pass & ~sent_q;
  always_comb begin
    out_lane = '0;  // the lowest lane of head_left (assigned last wins)
    for (int j = EmitLanes - 1; j >= 0; j--) begin
      if (head_left[j]) out_lane = LaneBits'(j);
    end
  end
  assign out_rec  = head_rec[RecWidth*out_lane +: RecWidth];
  assign out_fire = m_axis_tvalid_o && m_axis_tready_i;
  assign em_pop   = out_fire && ((head_left & ~(EmitLanes'(1) << out_lane)) == '0);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) sent_q <= '0;
    else if (em_pop) sent_q <= '0;
    else if (out_fire) sent_q <= sent_q | (EmitLanes'(1) << out_lane);
  end

  assign m_axis_tvalid_o = head_valid;
  assign m_axis_tdata_o  = {16'd0, out_rec[2*CoordWidth +: 8], 5'd0, head_lvl,
                            5'd0, out_rec[CoordWidth +: CoordWidth],
                            5'd0, out_rec[0 +: CoordWidth]};
  assign m_axis_tlast_o  = (pushed1_q == total_kept_q);

  assign fifo_max_en = (fifo_usage > fifo_max_q);
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) fifo_max_q <= '0;
    else if (fifo_max_en) fifo_max_q <= fifo_usage;
  end
  assign out_fifo_max_o = fifo_max_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) kept_count_o <= '0;
    else if (state_q == StDone) kept_count_o <= pushed_q;
  end

`ifndef SYNTHESIS
  // Credit keeps the emitter from ever offering a record to a full FIFO.
  a_no_push_full: assert property (@(posedge clk_i) disable iff (!rst_ni) push_q |-> push_ready);
  a_em_credit: assert property (@(posedge clk_i) disable iff (!rst_ni)
      32'(em_free_q) + 32'(fifo_usage) + 32'(rd_valid_q) + 32'(rd2_valid_q) +
          32'(rd3_valid_q) + 32'(rec_valid_q) + 32'(push_q) + 32'(drop_q) == 32'(OutDepth));
  // The registered read decision equals the comparison it stands for, a read is only issued
  // to a reading memory, and only inside the stored candidates.
  a_em_more: assert property (@(posedge clk_i) disable iff (!rst_ni)
      (state_q == StSum || state_q == StEmit) && !em_end_q |->
          em_more_q == (em_cnt_ok_q && em_idx_q < em_cnt_q));
  a_em_idx_next: assert property (@(posedge clk_i) disable iff (!rst_ni)
      em_idx_next_q == em_idx_q + CountWidth'(EmitLanes));
  // A group in the FIFO has a record to send.
  a_head_left: assert property (@(posedge clk_i) disable iff (!rst_ni)
      head_valid |-> head_left != '0);
  a_em_rd_on: assert property (@(posedge clk_i) disable iff (!rst_ni)
      em_issue |-> em_rd_on_q[LvlBits'(em_lvl_q)]);
  a_em_rd_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      em_issue |-> em_idx_q < em_lvl_count);
  if ((CandDepth & (CandDepth - 1)) != 0) begin : g_cand_depth
    $error("CandDepth must be a power of two (the emitter's read address wraps)");
  end
  // kpa_select checks that EmitLanes (its Lanes) is a power of two below CandDepth; the lane
  // index out_lane needs at least one bit.
  if (EmitLanes < 2) begin : g_emit_lanes
    $error("EmitLanes must be at least 2");
  end
  a_flush_end: assert property (@(posedge clk_i) disable iff (!rst_ni)
      flush_end_q == (state_q == StFlush && flush_q == FlushWidth'(FlushCycles)));
  a_flush_pre: assert property (@(posedge clk_i) disable iff (!rst_ni)
      flush_pre_q == (state_q == StFlush && flush_q == FlushWidth'(FlushCycles - 1)));
  // Each select's scan request is the sequencer's, and no scan is running when it comes.
  a_scan_req: assert property (@(posedge clk_i) disable iff (!rst_ni)
      scan_req_q == {MaxLevels{scan_pulse}} && (!flush_pre_q || scan_busy == '0));
  // The registered level flags equal their comparisons wherever they are read.
  a_lvl_on: assert property (@(posedge clk_i) disable iff (!rst_ni)
      start_en_q || state_q != StIdle || v_in_frame |-> lvl_on_q == lvl_on);
  a_levels_ok: assert property (@(posedge clk_i) disable iff (!rst_ni)
      state_q == StFlush && state_d == StScan |->
          levels_ok_q == levels_ok);
  // The registered idle is the flags' AND of the cycle before, and in StScan's first cycle a
  // level's busy flag is up (so scan_idle_q, read from the second, cannot end the state before
  // the scan).
  a_scan_idle: assert property (@(posedge clk_i) disable iff (!rst_ni)
      scan_idle_q == $past(scan_busy == '0));
  a_scan_seen: assert property (@(posedge clk_i) disable iff (!rst_ni)
      scan_wait_q |-> scan_busy != '0);
  // The sum is complete before the first record leaves.
  a_sum_done: assert property (@(posedge clk_i) disable iff (!rst_ni)
      push_q |-> state_q == StEmit && $past(state_q) == StEmit && sum_on_q == '0 &&
                 sum_or == '0 && sum_kept_q == '0);
  // The records that leave are exactly the kept count of the scan.
  a_kept_count: assert property (@(posedge clk_i) disable iff (!rst_ni)
      state_q == StDone |-> pushed_q == total_kept_q);
  // One start of frame per frame: no start while a frame is being processed.
  a_one_start: assert property (@(posedge clk_i) disable iff (!rst_ni)
      v_start || seq_start |-> state_q == StIdle);
  // The sequencer's lag: the first pixel comes with seq_start, in its last idle cycle.
  a_pix_in_run: assert property (@(posedge clk_i) disable iff (!rst_ni)
      v_pix_valid |-> state_q == StRun || state_q == StFlush || seq_start);
  a_frame_size: assert property (@(posedge clk_i) disable iff (!rst_ni)
      v_start |-> 32'(c_width[0 +: CoordWidth]) <= 32'(MaxWidth) &&
                  32'(c_height[0 +: CoordWidth]) <= 32'(MaxHeight));
  a_levels: assert property (@(posedge clk_i) disable iff (!rst_ni)
      v_start |-> c_levels >= 4'd1 && 32'(c_levels) <= 32'(MaxLevels));
  // The registered start enable: the taps of every enabled level are ready at the start, and
  // the configuration does not change while a frame is in flight.
  a_taps_at_start: assert property (@(posedge clk_i) disable iff (!rst_ni)
      v_start |-> taps_ready);
  a_cfg_held: assert property (@(posedge clk_i) disable iff (!rst_ni)
      state_q != StIdle || v_in_frame |=> $stable(cfg_q));
  a_out_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      m_axis_tvalid_o && !m_axis_tready_i |=> $stable({m_axis_tdata_o, m_axis_tlast_o}));
  a_in_frame_idle: assert property (@(posedge clk_i) disable iff (!rst_ni)
      v_in_frame |-> state_q == StRun || state_q == StIdle);
`endif

endmodule
