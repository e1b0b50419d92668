// kpa_mem_writer: the write half of the kpa_accel memory master (AXI4, 64-bit data, INCR
// bursts, AWSIZE 3, no IDs, responses in order).
//
// NumBytePorts byte streams (the level and blur images), each addressed byte by byte: a packer
// (kpa_accel_packer) into 64-bit words with strobes, flushed by flush_i at the stream's end;
// one word port (the output records) with back-pressure. Every port has its burst builder
// (kpa_accel_burst: bursts of up to MaxBeats beats, never across 4 KiB). A round-robin arbiter
// takes one burst command at a time, issues AW and streams its W beats (AW and the first W beat
// go out together), and counts the bursts whose B has not come back.
//
// Bandwidth: a burst of n beats occupies the W channel n + 1 cycles, so with bursts of 16
// beats the writer moves 7.5 bytes a cycle against the 2 x 1.44 bytes a cycle of pass 1 (level
// and blur images of all levels, one pixel a clock at level 0). The byte ports cannot be
// stalled (the detection pipeline has no back-pressure): a word arriving at a full FIFO is an
// assertion failure in simulation and sets fault_o (sticky) in hardware. With the FIFO depths
// below (32 words, 8 bursts a port) the memory may stop accepting writes for about 2 x 32 x 8
// = 512 cycles of level-0 pixels before a FIFO fills.
module kpa_mem_writer #(
  parameter int unsigned NumBytePorts = 16,
  parameter int unsigned DataDepth    = 32,
  parameter int unsigned CmdDepth     = 8,
  parameter int unsigned MaxBeats     = 16,
  localparam int unsigned NumPorts    = NumBytePorts + 1,
  localparam int unsigned SelWidth    = $clog2(NumPorts)
) (
  input  logic                      clk_i,
  input  logic                      rst_ni,
  // Byte ports.
  input  logic [NumBytePorts-1:0]    byte_valid_i,
  input  logic [NumBytePorts*64-1:0] byte_addr_i,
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
  output logic                      idle_o,       // nothing held, queued or unacknowledged
  output logic                      fault_o,      // a byte port found its FIFO full (sticky)
  output logic [31:0]               bresp_err_o   // B responses other than OKAY (since reset)
);

  logic [NumPorts-1:0]    p_valid, p_close, p_ready, cmd_valid, cmd_ready, dat_valid, dat_ready;
  logic [NumPorts-1:0]    p_empty, p_fault;
  logic [NumBytePorts-1:0] pk_pending;
  logic [60:0]            p_waddr [NumPorts];
  logic [63:0]            p_data [NumPorts];
  logic [7:0]             p_strb [NumPorts];
  logic [60:0]            cmd_waddr [NumPorts];
  logic [7:0]             cmd_len [NumPorts];
  logic [63:0]            dat_data [NumPorts];
  logic [7:0]             dat_strb [NumPorts];

  for (genvar i = 0; i < NumBytePorts; i++) begin : g_pack
    kpa_accel_packer u_pack (
      .clk_i,
      .rst_ni,
      .in_valid_i (byte_valid_i[i]),
      .in_addr_i  (byte_addr_i[64*i +: 64]),
      .in_byte_i  (byte_data_i[8*i +: 8]),
      .flush_i    (byte_flush_i[i]),
      .out_valid_o(p_valid[i]),
      .out_close_o(p_close[i]),
      .out_waddr_o(p_waddr[i]),
      .out_data_o (p_data[i]),
      .out_strb_o (p_strb[i]),
      .pending_o  (pk_pending[i])
    );
  end
  assign p_valid[NumBytePorts] = word_valid_i;
  assign p_close[NumBytePorts] = word_close_i && word_valid_i;
  assign p_waddr[NumBytePorts] = word_waddr_i;
  assign p_data[NumBytePorts]  = word_data_i;
  assign p_strb[NumBytePorts]  = 8'hff;
  assign word_ready_o          = p_ready[NumBytePorts];

  for (genvar i = 0; i < NumPorts; i++) begin : g_burst
    kpa_accel_burst #(.DataDepth(DataDepth), .CmdDepth(CmdDepth), .MaxBeats(MaxBeats)) u_burst (
      .clk_i,
      .rst_ni,
      .in_valid_i (p_valid[i]),
      .in_close_i (p_close[i]),
      .in_ready_o (p_ready[i]),
      .in_waddr_i (p_waddr[i]),
      .in_data_i  (p_data[i]),
      .in_strb_i  (p_strb[i]),
      .cmd_valid_o(cmd_valid[i]),
      .cmd_ready_i(cmd_ready[i]),
      .cmd_waddr_o(cmd_waddr[i]),
      .cmd_len_o  (cmd_len[i]),
      .dat_valid_o(dat_valid[i]),
      .dat_ready_i(dat_ready[i]),
      .dat_data_o (dat_data[i]),
      .dat_strb_o (dat_strb[i]),
      .empty_o    (p_empty[i]),
      .fault_o    (p_fault[i])
    );
  end

  // ------------------------------------------------------------------------------------------
  // Arbiter: round robin from the port after the last served one.
  // ------------------------------------------------------------------------------------------
  logic                busy_q, aw_pend_q;
  logic [SelWidth-1:0] sel_q, last_q, pick;
  logic                pick_any;
  logic [7:0]          beat_q, len_q;
  logic [63:0]         awaddr_q;
  logic                w_fire, w_last_fire;
  logic [31:0]         outstanding_q, bresp_err_q;
  logic                w_done_q;  // the burst's W beats have all gone

  always_comb begin
    pick     = '0;
    pick_any = 1'b0;
    for (int j = NumPorts; j >= 1; j--) begin
      // Candidate last_q + j (mod NumPorts); the lowest j wins (assigned last).
      logic [SelWidth-1:0] c;
      c = SelWidth'((32'(last_q) + 32'(j)) % NumPorts);
      if (cmd_valid[c]) begin
        pick     = c;
        pick_any = 1'b1;
      end
    end
  end

  for (genvar i = 0; i < NumPorts; i++) begin : g_pop
    assign cmd_ready[i] = !busy_q && pick_any && (pick == SelWidth'(i));
    assign dat_ready[i] = busy_q && !w_done_q && (sel_q == SelWidth'(i)) && wready_i;
  end

  assign awvalid_o   = aw_pend_q;
  assign awaddr_o    = awaddr_q;
  assign awlen_o     = len_q;
  assign wvalid_o    = busy_q && !w_done_q && dat_valid[sel_q];
  assign wdata_o     = dat_data[sel_q];
  assign wstrb_o     = dat_strb[sel_q];
  assign wlast_o     = (beat_q == len_q);
  assign w_fire      = wvalid_o && wready_i;
  assign w_last_fire = w_fire && wlast_o;
  assign bready_o    = 1'b1;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q        <= 1'b0;
      aw_pend_q     <= 1'b0;
      sel_q         <= '0;
      last_q        <= SelWidth'(NumPorts - 1);
      beat_q        <= '0;
      len_q         <= '0;
      awaddr_q      <= '0;
      w_done_q      <= 1'b0;
      outstanding_q <= '0;
      bresp_err_q   <= '0;
    end else begin
      if (!busy_q) begin
        if (pick_any) begin
          busy_q    <= 1'b1;
          aw_pend_q <= 1'b1;
          sel_q     <= pick;
          last_q    <= pick;
          awaddr_q  <= {cmd_waddr[pick], 3'b000};
          len_q     <= cmd_len[pick];
          beat_q    <= '0;
          w_done_q  <= 1'b0;
        end
      end else begin
        if (aw_pend_q && awready_i) aw_pend_q <= 1'b0;
        if (w_fire) beat_q <= beat_q + 1'b1;
        if (w_last_fire) w_done_q <= 1'b1;
        if ((w_done_q || w_last_fire) && (!aw_pend_q || awready_i)) busy_q <= 1'b0;
      end
      outstanding_q <= outstanding_q + 32'(awvalid_o && awready_i) - 32'(bvalid_i);
      if (bvalid_i && bresp_i != 2'b00) bresp_err_q <= bresp_err_q + 1'b1;
    end
  end

  assign idle_o      = !busy_q && (&p_empty) && !(|pk_pending) && (outstanding_q == '0);
  // The word port waits for room (in_ready_o): it cannot fault.
  assign fault_o     = |p_fault[NumBytePorts-1:0];
  logic unused_word_fault;
  assign unused_word_fault = p_fault[NumBytePorts];
  assign bresp_err_o = bresp_err_q;

`ifndef SYNTHESIS
  // AXI4 rules this master relies on and keeps.
  a_aw_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      awvalid_o && !awready_i |=> awvalid_o && $stable({awaddr_o, awlen_o}));
  a_w_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      wvalid_o && !wready_i |=> wvalid_o && $stable({wdata_o, wstrb_o, wlast_o}));
  // A taken burst's data is already queued: W never waits for it.
  a_w_data: assert property (@(posedge clk_i) disable iff (!rst_ni)
      busy_q && !w_done_q |-> dat_valid[sel_q]);
  a_aw_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      awvalid_o |-> 32'(awaddr_o[11:3]) + 32'(awlen_o) < 512);
  a_no_beat_after_last: assert property (@(posedge clk_i) disable iff (!rst_ni)
      w_done_q |-> !wvalid_o);
  a_b_expected: assert property (@(posedge clk_i) disable iff (!rst_ni)
      bvalid_i |-> outstanding_q != '0 || (awvalid_o && awready_i));
  // The byte ports have no back-pressure: their FIFOs never fill (see the header).
  for (genvar i = 0; i < NumBytePorts; i++) begin : g_a_port
    a_byte_port_ready: assert property (@(posedge clk_i) disable iff (!rst_ni)
        p_valid[i] || p_close[i] |-> p_ready[i]);
  end
`endif

endmodule
