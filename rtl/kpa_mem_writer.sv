// kpa_mem_writer: the write half of the kpa_accel memory master (AXI4, 64-bit data, INCR
// bursts, AWSIZE 3, no IDs, responses in order).
//
// NumBytePorts byte streams (the level images), each addressed byte by byte with an
// OffWidth-bit offset in its buffer, whose 8-aligned byte address (byte_base_i, one for every
// BasePorts consecutive ports) is added only at AW: a packer
// (kpa_mem_writer_packer) into 64-bit words with strobes, flushed by flush_i at the stream's end;
// one word port (the output records) with back-pressure. Every port has its burst builder
// (kpa_mem_writer_burst: bursts of up to MaxBeats beats, never across 4 KiB). An arbiter takes one
// burst command a cycle into AW and a queue of the bursts whose W beats are to go; W streams them
// back to back; the bursts taken and the B responses are counted (taken_o, acked_o, for the top's
// write fences). It serves round robin, but ports whose data FIFO is at least half full first
// (round robin among them): plain round robin over all ports would let the level-0 stream (a
// byte a clock) wait behind a full burst of every other port.
//
// Bandwidth: W beats go back to back (8 bytes a cycle while the memory takes them) against
// about 3.0 bytes a cycle of pass 1 at one pixel a clock (the level images of 8 levels are
// 3.0 times the frame). The byte ports cannot be
// stalled once their pixels exist (the detection pipeline has no back-pressure); instead hold_o
// rises while any byte port has at most Margin (10) words or CmdMargin (4) bursts of room, and
// the top then stops the input of kpa_detect. hold_o is a flip-flop (the OR over the ports is
// not on the input handshake's path), so it comes a cycle after the condition: after the
// input stops, each stream carries at most that cycle's pixel and the pixels in flight in the
// pipeline (the few of the input stages), at most a byte a cycle a port: under 8 words; the ninth word of Margin covers the packer's partial word, the tenth
// the word in the register between the packer and its burst builder (as the fourth burst of
// CmdMargin covers the burst that word may close). So a FIFO never
// overflows (asserted; in hardware fault_o, sticky, sets STATUS.BUS_ERROR of every later
// frame).
//
// AW takes a command in two registered steps: the pick (the port, its word offset and beats)
// and then the address (the port's buffer address plus the offset), so that neither the
// arbiter's search nor the 61-bit add is in series with the other.
//
// That register (a word, its strobes and the close a byte port) keeps the packer's word
// comparison and the burst builder's push in separate cycles: in one they were the whole top's
// worst path (docs/rtl.md, "Builds of fewer levels").
module kpa_mem_writer #(
  parameter int unsigned NumBytePorts  = 16,
  parameter int unsigned DataDepth     = 32,  // FIFO words of a byte port
  parameter int unsigned SmallFrom     = 16,  // byte ports from this one on have SmallDataDepth
  parameter int unsigned SmallDataDepth = 32, // (in the top: the smaller levels, slower streams)
  parameter int unsigned CmdDepth      = 8,   // FIFO bursts of a byte port
  parameter int unsigned WordDataDepth = 32,  // the same of the word port (back-pressure,
  parameter int unsigned WordCmdDepth  = 8,   // no hold margin)
  parameter int unsigned MaxBeats      = 16,
  parameter int unsigned Margin        = 10,  // see the header
  parameter int unsigned CmdMargin     = 4,
  parameter int unsigned OffWidth      = 32,  // bits of a byte port's offset
  parameter int unsigned BasePorts     = 1,   // consecutive byte ports that share a buffer
  localparam int unsigned NumBases     = NumBytePorts / BasePorts,
  localparam int unsigned NumPorts     = NumBytePorts + 1,
  localparam int unsigned SelWidth     = $clog2(NumPorts)
) (
  input  logic                      clk_i,
  input  logic                      rst_ni,
  // Byte ports.
  input  logic [NumBytePorts-1:0]    byte_valid_i,
  input  logic [NumBytePorts*OffWidth-1:0] byte_off_i,  // offset of the byte in the buffer
  input  logic [NumBases*64-1:0]     byte_base_i,  // the buffers' word addresses << 3 (bits
                                                   // 2:0 unused: the offsets carry them)
  input  logic [NumBytePorts*8-1:0]  byte_data_i,
  input  logic [NumBytePorts-1:0]    byte_flush_i,
  // Word port.
  input  logic                      word_valid_i,
  output logic                      word_ready_o,
  input  logic [60:0]               word_waddr_i,
  input  logic [63:0]               word_data_i,
  input  logic                      word_close_i,   // the last word of a burst
  // AXI4 write channels.
  output logic                      awvalid_o,
  input  logic                      awready_i,
  output logic [63:0]               awaddr_o,
  output logic [7:0]                awlen_o,
  output logic                      wvalid_o,
  input  logic                      wready_i,
  output logic [63:0]               wdata_o,
  output logic [7:0]                wstrb_o,
  output logic                      wlast_o,
  input  logic                      bvalid_i,
  output logic                      bready_o,
  input  logic [1:0]                bresp_i,
  // Status.
  output logic                      bytes_empty_o,  // the byte ports hold nothing: every burst
                                                    // of theirs is taken (counted in taken_o)
  output logic                      word_empty_o,   // likewise the word port
  output logic [31:0]               taken_o,      // bursts taken into AW so far (wraps)
  output logic [31:0]               acked_o,      // B responses so far (wraps): in AW order, so
                                                  // acked_o - t >= 0 says every burst of the
                                                  // first t has its B
  output logic                      hold_o,       // a byte port is close to full: stop input (a
                                                  // flip-flop, a cycle after the condition)
  output logic                      fault_o,      // a byte port found its FIFO full (sticky)
  output logic                      bresp_err_o   // a B response other than OKAY this cycle
);

  logic [NumPorts-1:0]    p_valid, p_close, p_ready, cmd_valid, cmd_ready, dat_valid, dat_ready;
  logic [NumPorts-1:0]    p_empty, p_fault, urgent, full_soon;
  logic [NumBytePorts-1:0] pk_pending, pk_valid, pk_close;
  logic [OffWidth-4:0]     pk_waddr [NumBytePorts];
  logic [63:0]             pk_data [NumBytePorts];
  logic [7:0]              pk_strb [NumBytePorts];
  logic [NumBytePorts-1:0] st_valid_q, st_close_q;
  logic [60:0]            p_waddr [NumPorts];  // word offsets (word port: word addresses)
  logic [63:0]            p_data [NumPorts];
  logic [7:0]             p_strb [NumPorts];
  logic [60:0]            cmd_waddr [NumPorts];
  logic [7:0]             cmd_len [NumPorts];
  logic [63:0]            dat_data [NumPorts];
  logic [7:0]             dat_strb [NumPorts];

  for (genvar i = 0; i < NumBytePorts; i++) begin : g_pack
    kpa_mem_writer_packer #(.AddrWidth(OffWidth)) u_pack (
      .clk_i,
      .rst_ni,
      .in_valid_i (byte_valid_i[i]),
      .in_addr_i  (byte_off_i[OffWidth*i +: OffWidth]),
      .in_byte_i  (byte_data_i[8*i +: 8]),
      .flush_i    (byte_flush_i[i]),
      .out_valid_o(pk_valid[i]),
      .out_close_o(pk_close[i]),
      .out_waddr_o(pk_waddr[i]),
      .out_data_o (pk_data[i]),
      .out_strb_o (pk_strb[i]),
      .pending_o  (pk_pending[i])
    );

    // The register between the packer and the burst builder (see the header).
    logic [OffWidth-4:0] st_waddr_q;
    logic [63:0] st_data_q;
    logic [7:0]  st_strb_q;
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        st_valid_q[i] <= 1'b0;
        st_close_q[i] <= 1'b0;
      end else begin
        st_valid_q[i] <= pk_valid[i];
        st_close_q[i] <= pk_close[i];
      end
    end
    always_ff @(posedge clk_i) begin
      if (pk_valid[i]) begin
        st_waddr_q <= pk_waddr[i];
        st_data_q  <= pk_data[i];
        st_strb_q  <= pk_strb[i];
      end
    end
    assign p_valid[i] = st_valid_q[i];
    assign p_close[i] = st_close_q[i];
    assign p_waddr[i] = 61'(st_waddr_q);
    assign p_data[i]  = st_data_q;
    assign p_strb[i]  = st_strb_q;
  end
  assign p_valid[NumBytePorts] = word_valid_i;
  assign p_close[NumBytePorts] = word_close_i && word_valid_i;
  assign p_waddr[NumBytePorts] = word_waddr_i;
  assign p_data[NumBytePorts]  = word_data_i;
  assign p_strb[NumBytePorts]  = 8'hff;
  assign word_ready_o          = p_ready[NumBytePorts];

  // The word offset at which a 4 KiB page of each buffer starts: its word address negated,
  // modulo 512, registered (the buffers' addresses are set a frame ahead of their first byte).
  logic [8:0] page_q [NumBases];
  always_ff @(posedge clk_i)
    for (int b = 0; b < NumBases; b++) page_q[b] <= 9'(0) - byte_base_i[64*b + 3 +: 9];

  for (genvar i = 0; i < NumPorts; i++) begin : g_burst
    localparam int unsigned Waddr = (i == NumBytePorts) ? 61 : OffWidth - 3;
    localparam int unsigned Depth = (i == NumBytePorts) ? WordDataDepth :
                                    (i >= SmallFrom)    ? SmallDataDepth : DataDepth;
    logic [Waddr-1:0] bw;
    kpa_mem_writer_burst #(
      .DataDepth(Depth),
      .CmdDepth ((i == NumBytePorts) ? WordCmdDepth : CmdDepth),
      .MaxBeats(MaxBeats), .Margin(Margin), .CmdMargin(CmdMargin), .WaddrWidth(Waddr)
    ) u_burst (
      .clk_i,
      .rst_ni,
      .page_i     ((i == NumBytePorts) ? 9'd0 : page_q[i / BasePorts]),
      .in_valid_i (p_valid[i]),
      .in_close_i (p_close[i]),
      .in_ready_o (p_ready[i]),
      .in_waddr_i (Waddr'(p_waddr[i])),
      .in_data_i  (p_data[i]),
      .in_strb_i  (p_strb[i]),
      .cmd_valid_o(cmd_valid[i]),
      .cmd_ready_i(cmd_ready[i]),
      .cmd_waddr_o(bw),
      .cmd_len_o  (cmd_len[i]),
      .dat_valid_o(dat_valid[i]),
      .dat_ready_i(dat_ready[i]),
      .dat_data_o (dat_data[i]),
      .dat_strb_o (dat_strb[i]),
      .empty_o    (p_empty[i]),
      .urgent_o   (urgent[i]),
      .full_soon_o(full_soon[i]),
      .fault_o    (p_fault[i])
    );
    assign cmd_waddr[i] = 61'(bw);
  end

  // ------------------------------------------------------------------------------------------
  // Arbiter: round robin from the port after the last served one.
  // ------------------------------------------------------------------------------------------
  // Pick stage: takes a command whenever the AW stage after it is free or moving on and the W
  // queue has room, so addresses run ahead of the data; AW stage: the address. W stage: the queue of (port, beats - 1) in AW order; beats go back to
  // back across bursts.
  localparam int unsigned WqDepth = 4;
  logic                aw_pend_q;
  logic [SelWidth-1:0] last_q, pick;
  logic                pick_any, take;
  logic                a_valid_q, a_word_q, a_adv;
  logic [$clog2(NumBases + 1)-1:0] a_bsel_q;
  logic [60:0]         a_off_q;
  logic [7:0]          a_len_q;
  logic [60:0]         a_base;
  logic [63:0]         awaddr_q;
  logic [7:0]          awlen_q;
  logic                wq_valid, wq_ready, wq_pop;
  logic [SelWidth-1:0] wsel;
  logic [7:0]          wlen;
  logic [7:0]          beat_q;
  logic                w_fire, w_last_fire;
  logic [31:0]         taken_q, acked_q;
  logic [$clog2(WqDepth + 1)-1:0] wq_usage;

  // The first wanting port after last_q, else the first wanting port at or below it: the
  // round robin from last_q + 1 (mod NumPorts), as two lowest-index searches over a mask of
  // the ports above last_q (no adder, no modulo on the path into take).
  logic [NumPorts-1:0] want, above, want_hi;
  assign want = ((cmd_valid & urgent) != '0) ? (cmd_valid & urgent) : cmd_valid;
  assign above[0] = 1'b0;
  for (genvar i = 1; i < NumPorts; i++) begin : g_above
    assign above[i] = (SelWidth'(i) > last_q);
  end
  assign want_hi = want & above;
  logic [SelWidth-1:0] pick_lo, pick_hi;
  always_comb begin
    // Lowest index of each (assigned last wins).
    pick_lo = '0;
    pick_hi = '0;
    for (int i = NumPorts - 1; i >= 0; i--) begin
      if (want[i]) pick_lo = SelWidth'(i);
      if (want_hi[i]) pick_hi = SelWidth'(i);
    end
  end
  assign pick     = (want_hi != '0) ? pick_hi : pick_lo;
  assign pick_any = (want != '0);

  assign a_adv = a_valid_q && (!aw_pend_q || awready_i);
  assign take  = pick_any && (!a_valid_q || a_adv) && wq_ready;

  // The buffer of a byte port (a constant a port: a mux, not a division).
  function automatic logic [$clog2(NumBases + 1)-1:0] bsel_of(logic [SelWidth-1:0] p);
    bsel_of = '0;
    for (int i = 0; i < NumBytePorts; i++)
      if (p == SelWidth'(i)) bsel_of = ($clog2(NumBases + 1))'(i / BasePorts);
  endfunction
  assign a_base = a_word_q ? 61'(0) : byte_base_i[64*a_bsel_q + 3 +: 61];

  for (genvar i = 0; i < NumPorts; i++) begin : g_pop
    assign cmd_ready[i] = take && (pick == SelWidth'(i));
    assign dat_ready[i] = wq_valid && (wsel == SelWidth'(i)) && wready_i;
  end

  kpa_fifo #(.Width(SelWidth + 8), .Depth(WqDepth)) u_wq (
    .clk_i,
    .rst_ni,
    .in_valid_i (take),
    .in_ready_o (wq_ready),
    .in_data_i  ({pick, cmd_len[pick]}),
    .out_valid_o(wq_valid),
    .out_ready_i(wq_pop),
    .out_data_o ({wsel, wlen}),
    .usage_o    (wq_usage)
  );

  assign awvalid_o   = aw_pend_q;
  assign awaddr_o    = awaddr_q;
  assign awlen_o     = awlen_q;
  assign wvalid_o    = wq_valid && dat_valid[wsel];
  assign wdata_o     = dat_data[wsel];
  assign wstrb_o     = dat_strb[wsel];
  assign wlast_o     = (beat_q == wlen);
  assign w_fire      = wvalid_o && wready_i;
  assign w_last_fire = w_fire && wlast_o;
  assign wq_pop      = w_last_fire;
  assign bready_o    = 1'b1;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      aw_pend_q     <= 1'b0;
      a_valid_q     <= 1'b0;
      a_word_q      <= 1'b0;
      a_bsel_q      <= '0;
      a_off_q       <= '0;
      a_len_q       <= '0;
      last_q        <= SelWidth'(NumPorts - 1);
      awaddr_q      <= '0;
      awlen_q       <= '0;
      beat_q        <= '0;
      taken_q       <= '0;
      acked_q       <= '0;
    end else begin
      if (take) begin
        a_valid_q <= 1'b1;
        last_q    <= pick;
        a_word_q  <= (pick == SelWidth'(NumBytePorts));
        a_bsel_q  <= bsel_of(pick);
        a_off_q   <= cmd_waddr[pick];
        a_len_q   <= cmd_len[pick];
      end else if (a_adv) begin
        a_valid_q <= 1'b0;
      end
      if (a_adv) begin
        aw_pend_q <= 1'b1;
        awaddr_q  <= {a_base + a_off_q, 3'b000};
        awlen_q   <= a_len_q;
      end else if (aw_pend_q && awready_i) begin
        aw_pend_q <= 1'b0;
      end
      if (w_last_fire) beat_q <= '0;
      else if (w_fire) beat_q <= beat_q + 1'b1;
      taken_q       <= taken_q + 32'(take);
      acked_q       <= acked_q + 32'(bvalid_i);
    end
  end

  assign bytes_empty_o = (&p_empty[NumBytePorts-1:0]) && !(|pk_pending) && !(|st_valid_q) &&
                         !(|st_close_q);
  assign word_empty_o  = p_empty[NumBytePorts];
  assign taken_o       = taken_q;
  assign acked_o       = acked_q;
  logic hold_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) hold_q <= 1'b0;
    else hold_q <= |full_soon[NumBytePorts-1:0];
  end
  assign hold_o = hold_q;
  // The word port waits for room (in_ready_o): it cannot fault.
  assign fault_o     = |p_fault[NumBytePorts-1:0];
  logic unused_word_fault;
  assign unused_word_fault = &{1'b0, p_fault[NumBytePorts], wq_usage, full_soon[NumBytePorts]};
  logic unused_base_low;  // the offsets carry the buffers' byte addresses modulo 8
  always_comb begin
    unused_base_low = 1'b0;
    for (int b = 0; b < NumBases; b++) unused_base_low |= |byte_base_i[64*b +: 3];
  end
  assign bresp_err_o = bvalid_i && bready_o && bresp_i != 2'b00;

`ifndef SYNTHESIS
  // AXI4 rules this master relies on and keeps.
  a_aw_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      awvalid_o && !awready_i |=> awvalid_o && $stable({awaddr_o, awlen_o}));
  a_w_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      wvalid_o && !wready_i |=> wvalid_o && $stable({wdata_o, wstrb_o, wlast_o}));
  // A taken burst's data is already queued: W never waits for it.
  a_w_data: assert property (@(posedge clk_i) disable iff (!rst_ni)
      wq_valid |-> dat_valid[wsel]);
  a_aw_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      awvalid_o |-> 32'(awaddr_o[11:3]) + 32'(awlen_o) < 512);
  a_b_expected: assert property (@(posedge clk_i) disable iff (!rst_ni)
      bvalid_i |-> taken_q - acked_q != 32'(aw_pend_q) + 32'(a_valid_q) || (awvalid_o && awready_i));
  // Every byte port's buffer is one of the bases.
  a_bases: assert property (@(posedge clk_i) NumBases * BasePorts == NumBytePorts);
  // The byte ports have no back-pressure: their FIFOs never fill (see the header).
  for (genvar i = 0; i < NumBytePorts; i++) begin : g_a_port
    a_byte_port_ready: assert property (@(posedge clk_i) disable iff (!rst_ni)
        p_valid[i] || p_close[i] |-> p_ready[i]);
  end
`endif

endmodule
