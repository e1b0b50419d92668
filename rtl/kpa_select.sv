// kpa_select: candidate memory, score histogram and the tie-inclusive cut-off of one level.
//
// During the frame every candidate (x, y, score) is appended to the candidate memory in raster
// order and counted in a 256-bin score histogram (read-modify-write; candidates are at least
// two cycles apart). A candidate that finds the memory full (capacity_i entries) is dropped,
// counted in dropped_o and flagged in overflow_o; it does not enter the histogram, so the
// kept set is the tie-inclusive best of what was stored.
//
// scan_i starts a 258-cycle pass over the histogram from bin 255 down, which clears every bin
// and finds cutoff_o = the largest s with count(score >= s) >= features_i (0 = keep all when
// fewer candidates were stored), and kept_o = count(score >= cutoff_o). features_i = 0 keeps
// nothing (KeyPointsFilter::retainBest with n = 0). This equals ORB's retainBest: the n-th best
// score and every candidate that ties with it. The emitter then reads the memory through
// rd_*: a candidate is kept when its score >= cutoff_o (and keep_none_o is low).
module kpa_select #(
  parameter int unsigned CandDepth = 4096,
  localparam int unsigned CoordWidth = 11,
  localparam int unsigned IdxWidth = $clog2(CandDepth),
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
  output logic                  overflow_o,
  output logic [31:0]           dropped_o,
  output logic [7:0]            cutoff_o,
  output logic                  keep_none_o,
  output logic [CountWidth-1:0] kept_o,
  input  logic                  rd_en_i,
  input  logic [IdxWidth-1:0]   rd_idx_i,
  output logic [RecWidth-1:0]   rd_data_o    // {score, y, x}, valid the cycle after rd_en_i
);

  // ------------------------------------------------------------------------------------------
  // Candidate memory.
  // ------------------------------------------------------------------------------------------
  logic [CountWidth-1:0] count_q;
  logic                  overflow_q;
  logic [31:0]           dropped_q;
  logic                  store;

  assign store = cand_valid_i && (count_q < capacity_i);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      count_q    <= '0;
      overflow_q <= 1'b0;
      dropped_q  <= '0;
    end else if (start_i) begin
      count_q    <= '0;
      overflow_q <= 1'b0;
      dropped_q  <= '0;
    end else if (cand_valid_i) begin
      if (store) begin
        count_q <= count_q + 1'b1;
      end else begin
        overflow_q <= 1'b1;
        dropped_q  <= dropped_q + 1'b1;
      end
    end
  end

  assign count_o    = count_q;
  assign overflow_o = overflow_q;
  assign dropped_o  = dropped_q;

  kpa_ram #(.Width(RecWidth), .Depth(CandDepth)) u_cands (
    .clk_i,
    .we_i   (store),
    .waddr_i(count_q[IdxWidth-1:0]),
    .wdata_i({cand_score_i, cand_y_i, cand_x_i}),
    .re_i   (rd_en_i),
    .raddr_i(rd_idx_i),
    .rdata_o(rd_data_o)
  );

  // ------------------------------------------------------------------------------------------
  // Histogram: increment during the frame, scan-and-clear at its end.
  // ------------------------------------------------------------------------------------------
  logic                  inc_q;       // second cycle of an increment
  logic [7:0]            inc_bin_q;
  logic                  scan_q;      // a scan read is issued this cycle
  logic [7:0]            scan_bin_q;  // bin read this cycle
  logic                  acc_q;       // the bin read last cycle is being accumulated
  logic [7:0]            acc_bin_q;
  logic [CountWidth-1:0] hist_rdata;
  logic                  hist_we;
  logic [7:0]            hist_waddr;
  logic [CountWidth-1:0] hist_wdata;
  logic                  hist_re;
  logic [7:0]            hist_raddr;

  always_comb begin
    hist_re    = 1'b0;
    hist_raddr = cand_score_i;
    hist_we    = 1'b0;
    hist_waddr = inc_bin_q;
    hist_wdata = hist_rdata + 1'b1;
    if (scan_q) begin
      hist_re    = 1'b1;
      hist_raddr = scan_bin_q;
    end else if (store) begin
      hist_re = 1'b1;
    end
    if (acc_q) begin
      hist_we    = 1'b1;
      hist_waddr = acc_bin_q;
      hist_wdata = '0;
    end else if (inc_q) begin
      hist_we = 1'b1;
    end
  end

  kpa_ram #(.Width(CountWidth), .Depth(256)) u_hist (
    .clk_i,
    .we_i   (hist_we),
    .waddr_i(hist_waddr),
    .wdata_i(hist_wdata),
    .re_i   (hist_re),
    .raddr_i(hist_raddr),
    .rdata_o(hist_rdata)
  );

  // Cut-off search: sum of the bins at and above the one being accumulated.
  logic [CountWidth:0]   sum_q, sum_d;
  logic                  found_q;
  logic [7:0]            cutoff_q;
  logic [CountWidth-1:0] kept_q;

  assign sum_d = sum_q + {1'b0, hist_rdata};

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      inc_q      <= 1'b0;
      scan_q     <= 1'b0;
      scan_bin_q <= 8'd255;
      acc_q      <= 1'b0;
      sum_q      <= '0;
      found_q    <= 1'b0;
      cutoff_q   <= '0;
      kept_q     <= '0;
    end else begin
      inc_q <= store && !scan_q;
      acc_q <= scan_q;
      if (scan_i && !scan_q && !acc_q) begin
        scan_q     <= 1'b1;
        scan_bin_q <= 8'd255;
        sum_q      <= '0;
        found_q    <= 1'b0;
        cutoff_q   <= '0;
        kept_q     <= count_q;  // keep all unless the cut-off is found
      end else if (scan_q) begin
        scan_bin_q <= scan_bin_q - 1'b1;
        if (scan_bin_q == 8'd0) scan_q <= 1'b0;
      end
      if (acc_q) begin
        sum_q <= sum_d;
        if (!found_q && features_i != 16'd0 && 32'(sum_d) >= 32'(features_i)) begin
          found_q  <= 1'b1;
          cutoff_q <= acc_bin_q;
          kept_q   <= sum_d[CountWidth-1:0];
        end
      end
    end
  end

  always_ff @(posedge clk_i) begin
    inc_bin_q <= cand_score_i;
    acc_bin_q <= scan_bin_q;
  end

  assign scan_busy_o = scan_q || acc_q;
  assign cutoff_o    = cutoff_q;
  assign keep_none_o = (features_i == 16'd0);
  assign kept_o      = (features_i == 16'd0) ? '0 : kept_q;

`ifndef SYNTHESIS
  // No candidate while the histogram is being scanned (the frame has ended).
  a_no_cand_in_scan: assert property (@(posedge clk_i) disable iff (!rst_ni)
      scan_busy_o |-> !cand_valid_i);
  // Increments never meet: candidates are at least two cycles apart.
  a_spacing: assert property (@(posedge clk_i) disable iff (!rst_ni)
      cand_valid_i |=> !cand_valid_i);
  a_count_bound: assert property (@(posedge clk_i) disable iff (!rst_ni)
      count_q <= capacity_i && int'(capacity_i) <= int'(CandDepth));
  a_rd_in_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rd_en_i |-> CountWidth'(rd_idx_i) < count_q);
`endif

endmodule
