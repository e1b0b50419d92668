// kpa_select: candidate memory, score histogram and the tie-inclusive cut-off of one level.
//
// During the frame every candidate (x, y, score) is appended to the candidate memory in raster
// order and counted in a 256-bin score histogram (the candidate registered as it arrives and
// again as it is stored, then a read-modify-write over four cycles: read, the block RAM's two
// read stages, its own output register the second, then register the count and write it
// incremented; candidates are at least two cycles apart). A candidate whose read comes before
// the previous candidate's write has reached the memory, and is of the same bin, takes that
// write's count instead; when that write is in the cycle of the read, the read is not made
// (the block RAM leaves a read of the address being written undefined). A candidate that
// finds the memory full (capacity_i entries) is dropped, counted in dropped_o and flagged in
// overflow_o; it does not enter the histogram, so the kept set is the tie-inclusive best of
// what was stored.
//
// The floor: a candidate is stored (and counted in the histogram) only when its score is at
// least floor_q, a lower bound of the cut-off that rises during the frame. floor_q steps to
// floor_q + 1 when the histogram's counts above floor_q, as written so far, are features_i or
// more: count(score >= floor_q + 1) >= features_i then holds for the frame's candidates, so
// the cut-off is at least floor_q + 1. Every candidate whose score reaches the cut-off was at
// or above the floor when it came, so it is stored and counted, and for every s at or above
// the last floor count(score >= s) is the same as without the floor: the cut-off, the kept
// count and the kept set are those of storing every candidate. What the floor saves is memory
// and the emitter's reads: the memory holds the candidates that were at the floor when they
// came, not all of them. counted_o counts every candidate but the dropped ones, stored or
// below the floor. The counts above the floor are taken from a copy of the histogram in
// distributed RAM (written with the block RAM, read asynchronously at floor_q + 1), one step
// every two cycles at most; a step waits while its data may be stale, so the floor may lag,
// never lead.
//
// scan_i starts a 260-cycle pass over the histogram from bin 255 down, which clears every bin
// and finds cutoff_o = the largest s with count(score >= s) >= features_i (0 = keep all when
// fewer candidates were stored), and kept_o = count(score >= cutoff_o). features_i = 0 keeps
// nothing (KeyPointsFilter::retainBest with n = 0). This equals ORB's retainBest: the n-th best
// score and every candidate that ties with it. The emitter then reads the memory through
// rd_*: a candidate is kept when its score >= cutoff_o (and keep_none_o is low). rd_en_i is a
// plain memory read enable: the emitter also reads on cycles whose output it does not take,
// and checks the reads it takes against count_o.
// The memory is Lanes banks of CandDepth / Lanes entries: candidate i in bank i mod Lanes at
// i / Lanes, so that a read returns Lanes consecutive candidates (rd_idx_i = i / Lanes, the
// candidate Lanes * rd_idx_i + j at lane j of rd_data_o), and the emitter reads Lanes a clock.
module kpa_select #(
  parameter int unsigned CandDepth = 4096,
  parameter int unsigned Lanes = 4,  // a power of two below CandDepth (checked below)
  localparam int unsigned CoordWidth = 11,
  localparam int unsigned IdxWidth = $clog2(CandDepth),
  localparam int unsigned LaneBits = $clog2(Lanes),
  localparam int unsigned RowWidth = IdxWidth - LaneBits,
  localparam int unsigned CountWidth = $clog2(CandDepth + 1),
  localparam int unsigned RecWidth = 2 * CoordWidth + 8
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic [CountWidth-1:0] capacity_i,
  input  logic [15:0]           features_i,
  input  logic                  start_i,
  input  logic                  cand_valid_i,
  input  logic [CoordWidth-1:0] cand_x_i,
  input  logic [CoordWidth-1:0] cand_y_i,
  input  logic [7:0]            cand_score_i,
  input  logic                  scan_i,
  output logic                  scan_busy_o,
  output logic [CountWidth-1:0] count_o,     // candidates stored this frame
  output logic [31:0]           counted_o,   // candidates this frame but the dropped ones
  output logic                  overflow_o,
  output logic [31:0]           dropped_o,
  output logic [7:0]            cutoff_o,
  output logic                  keep_none_o,
  output logic [CountWidth-1:0] kept_o,
  input  logic                  rd_en_i,
  input  logic [RowWidth-1:0]   rd_idx_i,    // candidates Lanes * rd_idx_i + j, j < Lanes
  output logic [Lanes*RecWidth-1:0] rd_data_o  // lane j at [RecWidth*j +: RecWidth]: {score, y,
                                               // x}, valid 2 cycles after rd_en_i
);

  // ------------------------------------------------------------------------------------------
  // Candidate memory. The candidate is registered as it arrives (cand_valid_q, cand_rec_q):
  // the FAST unit is placed by its line buffers, the select by its memories, and the route
  // between them is then the whole of a path.
  // ------------------------------------------------------------------------------------------
  logic                  cand_valid_q;
  logic [RecWidth-1:0]   cand_rec_q;   // {score, y, x}
  logic                  pass_q;       // its score is at least the floor as it arrived
  logic [7:0]            floor_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) cand_valid_q <= 1'b0;
    else cand_valid_q <= cand_valid_i;
  end
  always_ff @(posedge clk_i) begin
    cand_rec_q <= {cand_score_i, cand_y_i, cand_x_i};
    pass_q     <= (cand_score_i >= floor_q);
  end

  logic [CountWidth-1:0] count_q;
  logic [31:0]           counted_q;
  logic                  overflow_q;
  logic [31:0]           dropped_q;
  logic                  store;
  logic                  room_q;   // count_q < capacity_i, from the count of the cycle before
  logic [CountWidth:0]   count_p1_q;  // count_q + 1
  logic                  room_same, room_next;

  // The room for a candidate is a flip-flop (asserted: a_room; capacity_i is held in a frame).
  // Its two possible next values, with and without a store in this cycle, are one comparison
  // each from registers (count_p1_q is count_q + 1, kept beside it), and the store only
  // selects one of them, so that no carry chain lies between a candidate and room_q or the
  // memories' enables.
  assign store     = cand_valid_q && pass_q && room_q;
  assign room_same = count_q < capacity_i;
  assign room_next = count_p1_q < {1'b0, capacity_i};

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni)      room_q <= 1'b0;
    else if (start_i) room_q <= (capacity_i != '0);
    else              room_q <= store ? room_next : room_same;
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      count_q    <= '0;
      count_p1_q <= (CountWidth + 1)'(1);
      counted_q  <= '0;
      overflow_q <= 1'b0;
      dropped_q  <= '0;
    end else if (start_i) begin
      count_q    <= '0;
      count_p1_q <= (CountWidth + 1)'(1);
      counted_q  <= '0;
      overflow_q <= 1'b0;
      dropped_q  <= '0;
    end else if (cand_valid_q) begin
      if (store) begin
        count_q    <= count_q + 1'b1;
        count_p1_q <= count_p1_q + 1'b1;
      end
      if (pass_q && !room_q) begin
        overflow_q <= 1'b1;
        dropped_q  <= dropped_q + 1'b1;
      end else begin
        counted_q <= counted_q + 1'b1;
      end
    end
  end

  assign count_o    = count_q;
  assign counted_o  = counted_q;
  assign overflow_o = overflow_q;
  assign dropped_o  = dropped_q;

  // Read latency 2 (OutReg): the block RAM's own output register drives rd_data_o. The banks
  // hold the same bits as one memory of CandDepth entries, in as many block RAMs.
  for (genvar j = 0; j < Lanes; j++) begin : g_bank
    kpa_ram #(.Width(RecWidth), .Depth(CandDepth / Lanes), .OutReg(1'b1)) u_cands (
      .clk_i,
      .we_i   (store && (32'(count_q) % Lanes == j)),
      .waddr_i(count_q[IdxWidth-1:IdxWidth-RowWidth]),
      .wdata_i(cand_rec_q),
      .re_i   (rd_en_i),
      .raddr_i(rd_idx_i),
      .rdata_o(rd_data_o[RecWidth*j +: RecWidth])
    );
  end

  // ------------------------------------------------------------------------------------------
  // Histogram: increment during the frame, scan-and-clear at its end. The block RAM's read has
  // its output register (OutReg, latency 2), and hist_q registers the count, forwarded or read,
  // before anything else uses it.
  // A stored candidate is registered first (inc0_q, bin0_q), so that its read's enable and
  // address start at flip-flops. A candidate read in cycle c0 has inc1_q in c1, inc2_q in c2
  // (its read data out: forward or take it into hist_q, and the count + 1 into hist_p1_q) and
  // inc3_q in c3 (write hist_p1_q, so that the RAM's write data comes from a register through
  // one LUT). Whether its bin is being written in c0 (collide_q: the candidate in stage 3 has
  // the same bin) and so whether its read is made (rd0_q) are compared a cycle ahead, from
  // the arriving candidate and stage 2 (asserted: a_collide): the read enable is one gate from
  // flip-flops.
  // The only write that its read can miss is the previous candidate's, two or three cycles
  // before it (candidates at least two cycles apart): written in c1 (wr_q in c2, two cycles
  // apart) or in c0 (three apart; a read of that bin is then not made, and col2_q in c2 says
  // to take the count written in c0).
  // ------------------------------------------------------------------------------------------
  logic                  inc0_q, inc1_q, inc2_q, inc3_q;  // a candidate's count in stage 0..3
  logic [7:0]            bin0_q, bin1_q, bin2_q, bin3_q;
  logic                  col1_q, col2_q;  // its read was not made: its bin was written in c0
  logic                  collide_q;       // a candidate's bin is being written this cycle
  logic                  rd0_q;           // inc0_q && !collide_q: its read is made
  logic                  collide_d;       // collide_q of the next cycle
  logic                  scan_q;          // a scan read is issued this cycle
  logic [7:0]            scan_bin_q;      // bin read this cycle
  logic                  acc1_q, acc2_q;  // a scan read in its first and second read stage
  logic                  acc_q;           // the bin in hist_q is being accumulated and cleared
  logic [7:0]            acc1_bin_q, acc2_bin_q, acc_bin_q;
  logic [CountWidth-1:0] hist_rdata;
  logic [CountWidth-1:0] hist_fwd;        // the count, read or forwarded ...
  logic [CountWidth-1:0] hist_q;          // ... registered ...
  logic [CountWidth-1:0] hist_p1_q;       // ... and plus one (asserted: a_hist_p1)
  logic                  wr_q;            // an increment was written last cycle ...
  logic [7:0]            wr_bin_q;        // ... to this bin ...
  logic [CountWidth-1:0] wr_val_q;        // ... with this count
  logic [CountWidth-1:0] wr2_val_q;       // the count written two cycles ago
  logic                  hist_we;
  logic [7:0]            hist_waddr;
  logic [CountWidth-1:0] hist_wdata;
  logic                  hist_re;
  logic [7:0]            hist_raddr;

  assign collide_d = inc2_q && (bin2_q == cand_rec_q[2*CoordWidth +: 8]);

  always_comb begin
    hist_re    = 1'b0;
    hist_raddr = bin0_q;
    hist_we    = 1'b0;
    hist_waddr = bin3_q;
    hist_wdata = hist_p1_q;
    if (scan_q) begin
      hist_re    = 1'b1;
      hist_raddr = scan_bin_q;
    end else if (rd0_q) begin
      hist_re = 1'b1;
    end
    if (acc_q) begin
      hist_we    = 1'b1;
      hist_waddr = acc_bin_q;
      hist_wdata = '0;
    end else if (inc3_q) begin
      hist_we = 1'b1;
    end
  end

  kpa_ram #(.Width(CountWidth), .Depth(256), .OutReg(1'b1)) u_hist (
    .clk_i,
    .we_i   (hist_we),
    .waddr_i(hist_waddr),
    .wdata_i(hist_wdata),
    .re_i   (hist_re),
    .raddr_i(hist_raddr),
    .rdata_o(hist_rdata)
  );

  // The floor (see the header). hist_copy is the histogram as written (increments and the
  // scan's clearing writes). above_q is the sum of the copy's bins above floor_q (asserted:
  // a_above). th_q is bin floor_q + 1 of the copy as of the cycle before, th_ok_q that it still
  // is (no step and no write of that bin in that cycle), ge_q that above_q was at least
  // features_i in the cycle before: above_q only grows between steps, and a step clears th_ok_q
  // for the next cycle, so a step from these flip-flops is always on counts that hold.
  // ram_style: its read is registered (th_q), so Yosys would otherwise map the copy to a block
  // RAM a level (8 RAMB18 of the Zynq-7020 in the whole top, which then needs 144 of its 140
  // RAMB36; 8 DP16KD of the ECP5); as distributed RAM it is 20 RAM64M (Zynq) or 64
  // TRELLIS_DPR16X4 (ECP5) a level.
  (* ram_style = "distributed" *) logic [CountWidth-1:0] hist_copy [256];
  logic [CountWidth-1:0] above_q;
  logic [7:0]            floor_p1_q;  // floor_q + 1
  logic                  floor_max_q; // floor_q == 255
  logic [CountWidth-1:0] th_q;
  logic                  th_ok_q, ge_q;
  logic                  step;
  logic                  stepped_q;   // the floor stepped in the cycle before
  logic                  gt_q, gt_p1_q;  // an increment is written this cycle, above floor_q
                                         // / floor_p1_q as they were in the cycle before
  logic                  inc_above;   // an increment is written this cycle above the floor

  always_ff @(posedge clk_i) begin
    if (hist_we) hist_copy[hist_waddr] <= hist_wdata;
  end

  // live_q: from the level's start to its scan; the floor holds outside (the scan clears the
  // copy's bins, not above_q, which the next start clears).
  logic live_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) live_q <= 1'b0;
    else if (start_i) live_q <= 1'b1;
    else if (scan_i) live_q <= 1'b0;
  end

  // The increment written this cycle (inc3_q && !acc_q, to bin3_q) is compared with the floor a
  // cycle ahead, on bin2_q, against floor_q and floor_p1_q both (gt_q, gt_p1_q), so that no
  // comparison lies in series with above_q's sum. The floor it is counted against is floor_p1_q
  // of the cycle before if the floor steps now (steps are at least two cycles apart, so the
  // floor is then as it was in the cycle before) or stepped then; else floor_q of the cycle
  // before (asserted: a_inc_above).
  assign step      = th_ok_q && ge_q && !floor_max_q && live_q;
  assign inc_above = (step || stepped_q) ? gt_p1_q : gt_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      floor_q     <= '0;
      floor_p1_q  <= 8'd1;
      floor_max_q <= 1'b0;
      above_q     <= '0;
      th_ok_q     <= 1'b0;
      ge_q        <= 1'b0;
      stepped_q   <= 1'b0;
      gt_q        <= 1'b0;
      gt_p1_q     <= 1'b0;
    end else if (start_i) begin
      floor_q     <= '0;
      floor_p1_q  <= 8'd1;
      floor_max_q <= 1'b0;
      above_q     <= '0;
      th_ok_q     <= 1'b0;
      ge_q        <= 1'b0;
      stepped_q   <= 1'b0;
      gt_q        <= 1'b0;
      gt_p1_q     <= 1'b0;
    end else begin
      if (step) begin
        floor_q     <= floor_p1_q;
        floor_p1_q  <= floor_p1_q + 1'b1;
        floor_max_q <= (floor_p1_q == 8'd255);
        above_q     <= above_q - th_q + CountWidth'(inc_above);
      end else begin
        above_q     <= above_q + CountWidth'(inc_above);
      end
      th_ok_q   <= !step && !(hist_we && hist_waddr == floor_p1_q);
      ge_q      <= ({16'd0, above_q} >= (CountWidth + 16)'(features_i));
      stepped_q <= step;
      gt_q      <= inc2_q && !acc2_q && (bin2_q > floor_q);
      gt_p1_q   <= inc2_q && !acc2_q && (bin2_q > floor_p1_q);
    end
  end

  always_ff @(posedge clk_i) th_q <= hist_copy[floor_p1_q];

  always_comb begin
    if (inc2_q && col2_q) hist_fwd = wr2_val_q;
    else if (inc2_q && wr_q && bin2_q == wr_bin_q) hist_fwd = wr_val_q;
    else hist_fwd = hist_rdata;
  end

  always_ff @(posedge clk_i) begin
    hist_q    <= hist_fwd;
    hist_p1_q <= hist_fwd + 1'b1;
  end

  // Cut-off search: sum of the bins at and above the one being accumulated. need_m1_q is
  // features_i - 1 - sum_q (at least 0 until the cut-off is found), so the test sum_q + bin >=
  // features_i is bin > need_m1_q: the borrow of the subtraction need_m1_q - bin that also
  // gives need_m1_q's next value, one carry chain, not an addition and a comparison in series
  // (asserted: a_need). want_q is features_i != 0, taken at the scan's start.
  logic [CountWidth:0]   sum_q, sum_d;
  logic [16:0]           need_m1_q, need_m1_d;
  logic                  want_q;
  logic                  found_q;
  logic [7:0]            cutoff_q;
  logic [CountWidth-1:0] kept_q;

  assign sum_d     = sum_q + {1'b0, hist_q};
  assign need_m1_d = need_m1_q - 17'(hist_q);  // negative (bit 16): bin > need_m1_q

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      inc0_q     <= 1'b0;
      collide_q  <= 1'b0;
      rd0_q      <= 1'b0;
      inc1_q     <= 1'b0;
      inc2_q     <= 1'b0;
      inc3_q     <= 1'b0;
      wr_q       <= 1'b0;
      scan_q     <= 1'b0;
      scan_bin_q <= 8'd255;
      acc1_q     <= 1'b0;
      acc2_q     <= 1'b0;
      acc_q      <= 1'b0;
      sum_q      <= '0;
      need_m1_q  <= '0;
      want_q     <= 1'b0;
      found_q    <= 1'b0;
      cutoff_q   <= '0;
      kept_q     <= '0;
    end else begin
      inc0_q    <= store;
      collide_q <= collide_d;
      rd0_q     <= store && !collide_d;
      inc1_q    <= inc0_q && !scan_q;
      inc2_q    <= inc1_q;
      inc3_q    <= inc2_q;
      wr_q      <= inc3_q && !acc_q;
      acc1_q    <= scan_q;
      acc2_q    <= acc1_q;
      acc_q     <= acc2_q;
      if (scan_i && !scan_busy_o) begin
        scan_q     <= 1'b1;
        scan_bin_q <= 8'd255;
        sum_q      <= '0;
        need_m1_q  <= {1'b0, features_i} - 17'd1;
        want_q     <= (features_i != 16'd0);
        found_q    <= 1'b0;
        cutoff_q   <= '0;
        // Keep all unless the cut-off is found; none when no features are wanted (kept_o is
        // kept_q itself, so that no comparison with features_i is in series with its users).
        kept_q     <= (features_i == 16'd0) ? '0 : count_q;
      end else if (scan_q) begin
        scan_bin_q <= scan_bin_q - 1'b1;
        if (scan_bin_q == 8'd0) scan_q <= 1'b0;
      end
      if (acc_q) begin
        sum_q  <= sum_d;
        need_m1_q <= need_m1_d;  // of no use once found (may wrap then)
        if (!found_q && want_q && need_m1_d[16]) begin
          found_q  <= 1'b1;
          cutoff_q <= acc_bin_q;
          kept_q   <= sum_d[CountWidth-1:0];
        end
      end
    end
  end

  always_ff @(posedge clk_i) begin
    bin0_q     <= cand_rec_q[2*CoordWidth +: 8];
    bin1_q     <= bin0_q;
    bin2_q     <= bin1_q;
    bin3_q     <= bin2_q;
    col1_q     <= collide_q;
    col2_q     <= col1_q;
    wr_bin_q   <= bin3_q;
    wr_val_q   <= hist_wdata;
    wr2_val_q  <= wr_val_q;
    acc1_bin_q <= scan_bin_q;
    acc2_bin_q <= acc1_bin_q;
    acc_bin_q  <= acc2_bin_q;
  end

  // scan_busy_o = scan_q || acc1_q || acc2_q || acc_q as a flip-flop of its own, set from the
  // values those take in the next cycle (scan_q: a scan starts or goes on; acc1_q <= scan_q;
  // acc2_q <= acc1_q; acc_q <= acc2_q), so that the frame sequencer reads one flip-flop a level.
  logic busy_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) busy_q <= 1'b0;
    else busy_q <= (scan_i && !busy_q) || scan_q || acc1_q || acc2_q;
  end
  assign scan_busy_o = busy_q;
  assign cutoff_o    = cutoff_q;
  assign keep_none_o = (features_i == 16'd0);
  assign kept_o      = kept_q;

  if (Lanes == 0 || (Lanes & (Lanes - 1)) != 0 || Lanes >= CandDepth) begin : g_lanes
    $error("kpa_select: Lanes %0d must be a power of two below CandDepth", Lanes);
  end
  // need_m1_q - bin stays within 17 signed bits while the cut-off is not found.
  if (CandDepth > 65536) begin : g_cand_depth
    $error("kpa_select: CandDepth %0d is more than 65536", CandDepth);
  end

`ifndef SYNTHESIS
  // No candidate while the histogram is being scanned (the frame has ended).
  a_no_cand_in_scan: assert property (@(posedge clk_i) disable iff (!rst_ni)
      scan_busy_o |-> !cand_valid_i && !cand_valid_q);
  // Candidates are at least two cycles apart, so a read misses at most one write, the previous
  // candidate's (the forwarding above covers exactly that one).
  a_spacing: assert property (@(posedge clk_i) disable iff (!rst_ni)
      cand_valid_i |=> !cand_valid_i);
  // An increment never meets a clearing write (the scan starts after the last candidate).
  a_no_inc_in_clear: assert property (@(posedge clk_i) disable iff (!rst_ni)
      !(inc3_q && acc_q));
  a_no_inc_in_scan: assert property (@(posedge clk_i) disable iff (!rst_ni)
      !(inc0_q && scan_q));
  a_room: assert property (@(posedge clk_i) disable iff (!rst_ni)
      cand_valid_q |-> room_q == (count_q < capacity_i));
  a_count_p1: assert property (@(posedge clk_i) disable iff (!rst_ni)
      count_p1_q == {1'b0, count_q} + 1'b1);
  a_collide: assert property (@(posedge clk_i) disable iff (!rst_ni)
      collide_q == (inc3_q && (bin3_q == bin0_q)) && rd0_q == (inc0_q && !collide_q));
  a_hist_p1: assert property (@(posedge clk_i) disable iff (!rst_ni)
      hist_p1_q == hist_q + 1'b1);
  // The two forwarding cases never meet.
  a_one_forward: assert property (@(posedge clk_i) disable iff (!rst_ni)
      inc2_q && col2_q |-> !wr_q);
  a_busy: assert property (@(posedge clk_i) disable iff (!rst_ni)
      busy_q == (scan_q || acc1_q || acc2_q || acc_q));
  // While the cut-off is not found, need_m1_q = features_i - 1 - sum_q >= 0 (the borrow of
  // need_m1_q - bin is the comparison of the sum with features_i), and want_q is
  // features_i != 0 (held through the scan).
  a_need: assert property (@(posedge clk_i) disable iff (!rst_ni)
      (scan_q || acc1_q || acc2_q || acc_q) && !found_q && features_i != 16'd0 |->
          32'(need_m1_q) + 32'(sum_q) + 1 == 32'(features_i) && !need_m1_q[16]);
  a_want: assert property (@(posedge clk_i) disable iff (!rst_ni)
      acc1_q || acc2_q || acc_q |-> want_q == (features_i != 16'd0));
  // The floor's count: the copy's bins above the floor, and the copy is the histogram.
  logic [31:0] above_sum;
  always_comb begin
    above_sum = '0;
    for (int b = 0; b < 256; b++) if (8'(b) > floor_q) above_sum = above_sum + 32'(hist_copy[b]);
  end
  a_above: assert property (@(posedge clk_i) disable iff (!rst_ni)
      live_q |-> 32'(above_q) == above_sum);
  // The increment counted in above_q is the one written this cycle, above the floor of this
  // cycle, or above the floor it steps to when it steps.
  a_inc_above: assert property (@(posedge clk_i) disable iff (!rst_ni)
      live_q |-> inc_above == (inc3_q && !acc_q && bin3_q > (step ? floor_p1_q : floor_q)));
  a_floor_p1: assert property (@(posedge clk_i) disable iff (!rst_ni)
      floor_p1_q == floor_q + 1'b1 && floor_max_q == (floor_q == 8'd255));
  // The floor never passes the cut-off: every candidate that is kept was stored. After a scan
  // that wants features: the cut-off was found at or above the floor, or the floor is 0.
  a_floor_below_cutoff: assert property (@(posedge clk_i) disable iff (!rst_ni)
      $fell(busy_q) && want_q |-> (found_q && floor_q <= cutoff_q) || floor_q == '0);
  // A candidate is stored only below the capacity (checked where the count steps: between
  // frames count_q keeps the last frame's count, which a capacity programmed since may be
  // below).
  a_count_bound: assert property (@(posedge clk_i) disable iff (!rst_ni)
      store |-> count_q < capacity_i && int'(capacity_i) <= int'(CandDepth));
`endif

endmodule
