// kpa_regs: the AXI4-Lite register file of the kpa_accel top (docs/register-map.md), decoded
// with the generated package kpa_regmap_pkg (scripts/kpa_regmap.py from rtl/kpa_regmap.json).
//
// CTRL in the ap_ctrl_hs layout: AP_START (written by the host; accepted while the core can
// take a frame, core_ready_i, then cleared unless AUTO_RESTART is set), AP_DONE and AP_READY
// (set by the events, cleared by the read of CTRL; an event in the cycle of the read is kept),
// AP_IDLE (the core: no frame in progress), AUTO_RESTART. The core takes a frame while the
// previous one is still being described (kpa_accel), so core_ready_i may be high while
// core_idle_i is low. GIE/IER/ISR: ISR bits are set by done/ready when enabled in IER and
// toggled by writing 1; interrupt_o = GIE & |(ISR & IER). The configuration registers hold the
// 32 bits last written (byte strobes honoured); the core takes them at the accepted start. The
// status registers show the core's status inputs; CYCLES_HI reads the high half latched by the
// last read of CYCLES_LO.
//
// Addresses outside the map (holes, and the unaligned bytes of a register) answer SLVERR, read
// data 0, and a write there changes nothing. Writes to read-only registers answer OKAY and
// are ignored, as the register model does (sw/driver/register_model.cc).
// A build of fewer level units than the map's 8 (MaxLevels, read as MAX_LEVELS) keeps the map:
// the per-level registers of the levels it lacks answer OKAY, read 0 and ignore writes.
//
// One write and one read in flight: AW and W are taken independently; the write address is
// decoded into flip-flops the cycle after AW is taken (one select a register), and the write is
// done when both are held, the decode is in and no B is pending, so no address decode runs in
// series with the registers' enables. A read takes its address into a register with AR, is
// decoded the cycle after (that is when CTRL's read clears AP_DONE and AP_READY and CYCLES_LO's
// latches CYCLES_HI) and answers the cycle after that: no address decode runs from the AR
// pins, so the read mux is register to register.
module kpa_regs
  import kpa_regmap_pkg::*;
#(
  parameter int unsigned MaxWidth  = 1920,
  parameter int unsigned MaxHeight = 1080,
  parameter int unsigned MaxLevels = 8
) (
  input  logic                   clk_i,
  input  logic                   rst_ni,
  // AXI4-Lite slave.
  input  logic                   awvalid_i,
  output logic                   awready_o,
  input  logic [9:0]             awaddr_i,
  input  logic                   wvalid_i,
  output logic                   wready_o,
  input  logic [31:0]            wdata_i,
  input  logic [3:0]             wstrb_i,
  output logic                   bvalid_o,
  input  logic                   bready_i,
  output logic [1:0]             bresp_o,
  input  logic                   arvalid_i,
  output logic                   arready_o,
  input  logic [9:0]             araddr_i,
  output logic                   rvalid_o,
  input  logic                   rready_i,
  output logic [31:0]            rdata_o,
  output logic [1:0]             rresp_o,
  output logic                   interrupt_o,
  // Core handshake.
  input  logic                   core_idle_i,   // no frame in progress (AP_IDLE)
  input  logic                   core_ready_i,  // a start can be accepted now
  output logic                   start_o,     // one pulse: the start is accepted
  input  logic                   done_i,      // one pulse: the frame is done
  // Configuration (the registers as written).
  output logic [31:0]            width_o,
  output logic [31:0]            height_o,
  output logic [31:0]            levels_o,
  output logic [31:0]            threshold_o,
  output logic [31:0]            bins_o,
  output logic [31:0]            input_o,
  output logic [MaxLevels*32-1:0] level_width_o,
  output logic [MaxLevels*32-1:0] level_height_o,
  output logic [MaxLevels*32-1:0] level_features_o,
  output logic [63:0]            frame_addr_o,
  output logic [63:0]            level_addr_o,
  output logic [63:0]            cand_addr_o,
  output logic [63:0]            out_addr_o,
  output logic [31:0]            level_bytes_o,
  output logic [31:0]            cand_capacity_o,
  output logic [31:0]            out_capacity_o,
  // Status of the last frame.
  input  logic [31:0]            status_i,
  input  logic [31:0]            out_count_i,
  input  logic [31:0]            out_dropped_i,
  input  logic [31:0]            stream_errors_i,
  input  logic [63:0]            cycles_i,
  input  logic [MaxLevels*32-1:0] cand_count_i,
  input  logic [MaxLevels*32-1:0] cand_dropped_i,
  input  logic [MaxLevels*32-1:0] cutoff_i,
  input  logic [MaxLevels*32-1:0] kept_i
);

  localparam logic [1:0] RespOkay   = 2'b00;
  localparam logic [1:0] RespSlvErr = 2'b10;

  // Configuration registers, one index a 32-bit word of the window.
  typedef enum logic [4:0] {
    CfgWidth, CfgHeight, CfgLevels, CfgThreshold, CfgFeatures, CfgBins, CfgInput,
    CfgFrameLo, CfgFrameHi, CfgLevelLo, CfgLevelHi, CfgCandLo, CfgCandHi,
    CfgOutLo, CfgOutHi, CfgLevelBytes, CfgCandCapacity, CfgOutCapacity, CfgNone
  } cfg_e;
  localparam int unsigned NumCfg = 18;

  logic [31:0] cfg_q [NumCfg];
  logic [31:0] lw_q [MaxLevels];
  logic [31:0] lh_q [MaxLevels];
  logic [31:0] lf_q [MaxLevels];

  // Which configuration register an address is (CfgNone: not one).
  function automatic cfg_e cfg_of(logic [9:0] a);
    unique case (a)
      WidthOffset:        cfg_of = CfgWidth;
      HeightOffset:       cfg_of = CfgHeight;
      LevelsOffset:       cfg_of = CfgLevels;
      ThresholdOffset:    cfg_of = CfgThreshold;
      FeaturesOffset:     cfg_of = CfgFeatures;
      BinsOffset:         cfg_of = CfgBins;
      InputOffset:        cfg_of = CfgInput;
      FrameAddrLoOffset:  cfg_of = CfgFrameLo;
      FrameAddrHiOffset:  cfg_of = CfgFrameHi;
      LevelAddrLoOffset:  cfg_of = CfgLevelLo;
      LevelAddrHiOffset:  cfg_of = CfgLevelHi;
      CandAddrLoOffset:   cfg_of = CfgCandLo;
      CandAddrHiOffset:   cfg_of = CfgCandHi;
      OutAddrLoOffset:    cfg_of = CfgOutLo;
      OutAddrHiOffset:    cfg_of = CfgOutHi;
      LevelBytesOffset:   cfg_of = CfgLevelBytes;
      CandCapacityOffset: cfg_of = CfgCandCapacity;
      OutCapacityOffset:  cfg_of = CfgOutCapacity;
      default:            cfg_of = CfgNone;
    endcase
  endfunction

  // An element of a per-level register array of the map: a inside [base, base + count*4),
  // aligned (every array has the map's LevelWidthCount elements, one a level).
  function automatic logic in_array(logic [9:0] a, logic [9:0] base);
    in_array = (a >= base) && (32'(a) < 32'(base) + 4 * LevelWidthCount) && (a[1:0] == 2'b00);
  endfunction
  // An element of a level this build has (below MaxLevels): the others read 0 and ignore
  // writes, like the unused levels of a configuration.
  function automatic logic in_level(logic [9:0] a, logic [9:0] base);
    in_level = in_array(a, base) && ((32'(a) - 32'(base)) >> 2) < 32'(MaxLevels);
  endfunction
  function automatic int unsigned elem(logic [9:0] a, logic [9:0] base);
    elem = (32'(a) - 32'(base)) >> 2;
  endfunction

  function automatic logic [31:0] merge(logic [31:0] old, logic [31:0] v, logic [3:0] strb);
    for (int b = 0; b < 4; b++) if (strb[b]) old[8*b +: 8] = v[8*b +: 8];
    merge = old;
  endfunction

  // ------------------------------------------------------------------------------------------
  // Write channel.
  // ------------------------------------------------------------------------------------------
  logic        aw_held_q, w_held_q, bvalid_q;
  logic [9:0]  awaddr_q;
  logic [31:0] wdata_q;
  logic [3:0]  wstrb_q;
  logic [1:0]  bresp_q;
  logic        wr_do;
  // The decode of awaddr_q, registered: valid from the cycle after AW is taken (aw_dec_q) while
  // aw_held_q holds the address.
  logic                 aw_dec_q;
  logic                 wr_known_q;   // the write address is a register of the map
  logic [NumCfg-1:0]    wsel_cfg_q;
  logic [MaxLevels-1:0] wsel_lw_q, wsel_lh_q, wsel_lf_q;
  logic                 wsel_ctrl_q, wsel_gie_q, wsel_ier_q, wsel_isr_q;

  assign awready_o = !aw_held_q;
  assign wready_o  = !w_held_q;
  assign bvalid_o  = bvalid_q;
  assign bresp_o   = bresp_q;
  assign wr_do     = aw_held_q && aw_dec_q && w_held_q && !bvalid_q;

  function automatic logic known(logic [9:0] a);
    known = (cfg_of(a) != CfgNone) || in_array(a, LevelWidthOffset) ||
            in_array(a, LevelHeightOffset) || in_array(a, LevelFeaturesOffset) ||
            in_array(a, CandCountOffset) || in_array(a, CandDroppedOffset) ||
            in_array(a, CutoffOffset) || in_array(a, KeptOffset) ||
            a == CtrlOffset || a == GieOffset || a == IerOffset || a == IsrOffset ||
            a == IdOffset || a == VersionOffset || a == MaxFrameOffset ||
            a == MaxLevelsOffset || a == StatusOffset || a == OutCountOffset ||
            a == OutDroppedOffset || a == StreamErrorsOffset || a == CyclesLoOffset ||
            a == CyclesHiOffset;
  endfunction

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) aw_dec_q <= 1'b0;
    else         aw_dec_q <= aw_held_q;
  end
  always_ff @(posedge clk_i) begin
    wr_known_q  <= known(awaddr_q);
    for (int i = 0; i < NumCfg; i++) wsel_cfg_q[i] <= cfg_of(awaddr_q) == cfg_e'(i);
    for (int k = 0; k < MaxLevels; k++) begin
      wsel_lw_q[k] <= in_level(awaddr_q, LevelWidthOffset) &&
                      elem(awaddr_q, LevelWidthOffset) == k;
      wsel_lh_q[k] <= in_level(awaddr_q, LevelHeightOffset) &&
                      elem(awaddr_q, LevelHeightOffset) == k;
      wsel_lf_q[k] <= in_level(awaddr_q, LevelFeaturesOffset) &&
                      elem(awaddr_q, LevelFeaturesOffset) == k;
    end
    wsel_ctrl_q <= awaddr_q == CtrlOffset;
    wsel_gie_q  <= awaddr_q == GieOffset;
    wsel_ier_q  <= awaddr_q == IerOffset;
    wsel_isr_q  <= awaddr_q == IsrOffset;
  end

  // ------------------------------------------------------------------------------------------
  // CTRL, interrupts.
  // ------------------------------------------------------------------------------------------
  logic ap_start_q, ap_done_q, ap_ready_q, auto_restart_q;
  logic gie_q;
  logic [1:0] ier_q, isr_q;
  logic rd_ctrl;     // CTRL is read this cycle (clears AP_DONE, AP_READY)
  logic accept;

  assign accept  = ap_start_q && core_ready_i;
  assign start_o = accept;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      aw_held_q      <= 1'b0;
      w_held_q       <= 1'b0;
      bvalid_q       <= 1'b0;
      awaddr_q       <= '0;
      wdata_q        <= '0;
      wstrb_q        <= '0;
      bresp_q        <= RespOkay;
      ap_start_q     <= 1'b0;
      ap_done_q      <= 1'b0;
      ap_ready_q     <= 1'b0;
      auto_restart_q <= 1'b0;
      gie_q          <= 1'b0;
      ier_q          <= '0;
      isr_q          <= '0;
      for (int i = 0; i < NumCfg; i++) cfg_q[i] <= '0;
      for (int k = 0; k < MaxLevels; k++) begin
        lw_q[k] <= '0;
        lh_q[k] <= '0;
        lf_q[k] <= '0;
      end
    end else begin
      if (awvalid_i && awready_o) begin
        aw_held_q <= 1'b1;
        awaddr_q  <= awaddr_i;
      end
      if (wvalid_i && wready_o) begin
        w_held_q <= 1'b1;
        wdata_q  <= wdata_i;
        wstrb_q  <= wstrb_i;
      end
      if (bvalid_q && bready_i) bvalid_q <= 1'b0;

      // Events first; a host write in the same cycle comes after them.
      if (accept) begin
        ap_ready_q <= 1'b1;
        if (!auto_restart_q) ap_start_q <= 1'b0;
        if (ier_q[1]) isr_q[1] <= 1'b1;
      end
      if (done_i && ier_q[0]) isr_q[0] <= 1'b1;
      if (rd_ctrl) begin
        ap_done_q  <= done_i;
        ap_ready_q <= accept;
      end else if (done_i) begin
        ap_done_q <= 1'b1;
      end

      if (wr_do) begin
        aw_held_q <= 1'b0;
        w_held_q  <= 1'b0;
        bvalid_q  <= 1'b1;
        bresp_q   <= wr_known_q ? RespOkay : RespSlvErr;
        for (int i = 0; i < NumCfg; i++)
          if (wsel_cfg_q[i]) cfg_q[i] <= merge(cfg_q[i], wdata_q, wstrb_q);
        for (int k = 0; k < MaxLevels; k++) begin
          if (wsel_lw_q[k]) lw_q[k] <= merge(lw_q[k], wdata_q, wstrb_q);
          if (wsel_lh_q[k]) lh_q[k] <= merge(lh_q[k], wdata_q, wstrb_q);
          if (wsel_lf_q[k]) lf_q[k] <= merge(lf_q[k], wdata_q, wstrb_q);
        end
        if (wsel_ctrl_q && wstrb_q[0]) begin
          // A start written while one is being accepted is a new request.
          ap_start_q     <= wdata_q[CtrlApStartBit];
          auto_restart_q <= wdata_q[CtrlAutoRestartBit];
        end
        if (wsel_gie_q && wstrb_q[0]) gie_q <= wdata_q[GieEnableBit];
        if (wsel_ier_q && wstrb_q[0]) ier_q <= {wdata_q[IerReadyBit], wdata_q[IerDoneBit]};
        if (wsel_isr_q && wstrb_q[0]) begin
          // Toggle; an event of this cycle sets the bit after the toggle.
          isr_q[0] <= (isr_q[0] ^ wdata_q[IsrDoneBit]) | (done_i && ier_q[0]);
          isr_q[1] <= (isr_q[1] ^ wdata_q[IsrReadyBit]) | (accept && ier_q[1]);
        end
      end
    end
  end

  assign interrupt_o = gie_q && ((isr_q & ier_q) != '0);

  // ------------------------------------------------------------------------------------------
  // Read channel.
  // ------------------------------------------------------------------------------------------
  logic        rvalid_q, rd_pend_q;
  logic [9:0]  araddr_q;
  logic [31:0] rdata_q;
  logic [1:0]  rresp_q;
  logic [31:0] cycles_hi_q;
  logic        rd_do;
  logic [31:0] rd_val;

  assign arready_o = !rvalid_q && !rd_pend_q;
  assign rd_do     = rd_pend_q;   // the decode cycle of the read in araddr_q
  assign rd_ctrl   = rd_do && (araddr_q == CtrlOffset);
  assign rvalid_o  = rvalid_q;
  assign rdata_o   = rdata_q;
  assign rresp_o   = rresp_q;

  always_comb begin
    cfg_e c;
    c      = cfg_of(araddr_q);
    rd_val = '0;
    if (c != CfgNone) rd_val = cfg_q[c];
    if (in_level(araddr_q, LevelWidthOffset)) rd_val = lw_q[elem(araddr_q, LevelWidthOffset)];
    if (in_level(araddr_q, LevelHeightOffset)) rd_val = lh_q[elem(araddr_q, LevelHeightOffset)];
    if (in_level(araddr_q, LevelFeaturesOffset))
      rd_val = lf_q[elem(araddr_q, LevelFeaturesOffset)];
    if (in_level(araddr_q, CandCountOffset))
      rd_val = cand_count_i[32*elem(araddr_q, CandCountOffset) +: 32];
    if (in_level(araddr_q, CandDroppedOffset))
      rd_val = cand_dropped_i[32*elem(araddr_q, CandDroppedOffset) +: 32];
    if (in_level(araddr_q, CutoffOffset)) rd_val = cutoff_i[32*elem(araddr_q, CutoffOffset) +: 32];
    if (in_level(araddr_q, KeptOffset)) rd_val = kept_i[32*elem(araddr_q, KeptOffset) +: 32];
    unique case (araddr_q)
      CtrlOffset: begin
        rd_val[CtrlApStartBit]     = ap_start_q;
        rd_val[CtrlApDoneBit]      = ap_done_q;
        rd_val[CtrlApIdleBit]      = core_idle_i;
        rd_val[CtrlApReadyBit]     = ap_ready_q;
        rd_val[CtrlAutoRestartBit] = auto_restart_q;
      end
      GieOffset:          rd_val[GieEnableBit] = gie_q;
      IerOffset:          rd_val[1:0] = ier_q;
      IsrOffset:          rd_val[1:0] = isr_q;
      IdOffset:           rd_val = KpaId;
      VersionOffset:      rd_val = KpaVersion;
      MaxFrameOffset:     rd_val = {16'(MaxHeight), 16'(MaxWidth)};
      MaxLevelsOffset:    rd_val = 32'(MaxLevels);
      StatusOffset:       rd_val = status_i;
      OutCountOffset:     rd_val = out_count_i;
      OutDroppedOffset:   rd_val = out_dropped_i;
      StreamErrorsOffset: rd_val = stream_errors_i;
      CyclesLoOffset:     rd_val = cycles_i[31:0];
      CyclesHiOffset:     rd_val = cycles_hi_q;
      default: ;
    endcase
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      rd_pend_q   <= 1'b0;
      araddr_q    <= '0;
      rvalid_q    <= 1'b0;
      rdata_q     <= '0;
      rresp_q     <= RespOkay;
      cycles_hi_q <= '0;
    end else begin
      if (arvalid_i && arready_o) begin
        rd_pend_q <= 1'b1;
        araddr_q  <= araddr_i;
      end
      if (rvalid_q && rready_i) rvalid_q <= 1'b0;
      if (rd_do) begin
        rd_pend_q <= 1'b0;
        rvalid_q  <= 1'b1;
        rdata_q   <= known(araddr_q) ? rd_val : '0;
        rresp_q   <= known(araddr_q) ? RespOkay : RespSlvErr;
        if (araddr_q == CyclesLoOffset) cycles_hi_q <= cycles_i[63:32];
      end
    end
  end

  // ------------------------------------------------------------------------------------------
  // Configuration out.
  // ------------------------------------------------------------------------------------------
  assign width_o         = cfg_q[CfgWidth];
  assign height_o        = cfg_q[CfgHeight];
  assign levels_o        = cfg_q[CfgLevels];
  assign threshold_o     = cfg_q[CfgThreshold];
  assign bins_o          = cfg_q[CfgBins];
  assign input_o         = cfg_q[CfgInput];
  assign frame_addr_o    = {cfg_q[CfgFrameHi], cfg_q[CfgFrameLo]};
  assign level_addr_o    = {cfg_q[CfgLevelHi], cfg_q[CfgLevelLo]};
  assign cand_addr_o     = {cfg_q[CfgCandHi], cfg_q[CfgCandLo]};
  assign out_addr_o      = {cfg_q[CfgOutHi], cfg_q[CfgOutLo]};
  assign level_bytes_o   = cfg_q[CfgLevelBytes];
  assign cand_capacity_o = cfg_q[CfgCandCapacity];
  assign out_capacity_o  = cfg_q[CfgOutCapacity];
  for (genvar k = 0; k < MaxLevels; k++) begin : g_lvl
    assign level_width_o[32*k +: 32]    = lw_q[k];
    assign level_height_o[32*k +: 32]   = lh_q[k];
    assign level_features_o[32*k +: 32] = lf_q[k];
  end

`ifndef SYNTHESIS
  // AXI4-Lite: a response is held until taken.
  a_b_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      bvalid_o && !bready_i |=> bvalid_o && $stable(bresp_o));
  a_r_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rvalid_o && !rready_i |=> rvalid_o && $stable({rdata_o, rresp_o}));
  // The map has an element of each per-level array for every level of this build (MAX_LEVELS
  // is 1 to 8), and they all have the same count.
  a_max_levels: assert property (@(posedge clk_i) MaxLevels >= 1 && MaxLevels <= LevelWidthCount
      && LevelHeightCount == LevelWidthCount && LevelFeaturesCount == LevelWidthCount
      && CandCountCount == LevelWidthCount && CandDroppedCount == LevelWidthCount
      && CutoffCount == LevelWidthCount && KeptCount == LevelWidthCount);
`endif

endmodule
