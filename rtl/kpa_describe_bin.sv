// kpa_describe_bin: the angle bin of a moment vector (m10, m01) by the exact integer rule
// kpa::AngleBin (golden/constants.h) with the generated Q1.14 boundary tables.
//
// cross_j = C_j * m01 - S_j * m10 for boundary j; the bin is the last b >= 1 with
// cross_(b-1) > 0 and cross_b <= 0, else 0 (b = 0 is the default, so its own test never
// changes the result; a zero vector gets 0, as in AngleBin). The boundaries are scanned one a
// clock through a five-stage pipeline: table read, four 16 x 12-bit products (each fits one
// 18x18 multiplier: m = mh * 2^11 + ml with mh signed, ml unsigned 11 bits), two differences,
// the 40-bit recombination, the sign. start_i to done_o: Bins + 6 cycles.
module kpa_describe_bin (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        start_i,   // accepted when !busy_o
  input  logic        bins64_i,  // 1: 64 bins, 0: 32
  input  logic [21:0] m10_i,     // s22, |m| < 2^21
  input  logic [21:0] m01_i,
  output logic        busy_o,
  output logic        done_o,    // one pulse; bin_o valid from then until the next start
  output logic [5:0]  bin_o
);

  // ------------------------------------------------------------------------------------------
  // Issue: boundary index j = 0 .. Bins-1, one a clock.
  // ------------------------------------------------------------------------------------------
  logic        issue_q;
  logic [5:0]  j_q;
  logic        bins64_q;
  logic        last_j;
  logic signed [10:0] m10h_q, m01h_q;  // m >>> 11
  logic signed [11:0] m10l_q, m01l_q;  // m[10:0], zero-extended

  assign last_j = bins64_q ? (j_q == 6'd63) : (j_q == 6'd31);

  // Stage 1: the boundary direction of j.
  logic               v1_q;
  logic [5:0]         j1_q;
  logic signed [15:0] c1_q, s1_q;
  // Stage 2: partial products.
  logic               v2_q;
  logic [5:0]         j2_q;
  logic signed [26:0] ch2_q, sh2_q;  // C * mh, S * mh
  logic signed [27:0] cl2_q, sl2_q;  // C * ml, S * ml
  // Stage 3: high and low differences.
  logic               v3_q;
  logic [5:0]         j3_q;
  logic signed [27:0] hi3_q;
  logic signed [28:0] lo3_q;
  // Stage 4: cross_j.
  logic               v4_q;
  logic [5:0]         j4_q;
  logic signed [39:0] cross4_q;
  // Stage 5: cross_j > 0.
  logic               v5_q;
  logic [5:0]         j5_q;
  logic               pos5_q;
  logic               last5;
  // Scan.
  logic               prev_pos_q;
  logic [5:0]         bin_q;
  logic               done_q;

  assign last5 = bins64_q ? (j5_q == 6'd63) : (j5_q == 6'd31);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      issue_q    <= 1'b0;
      j_q        <= '0;
      bins64_q   <= 1'b0;
      v1_q       <= 1'b0;
      v2_q       <= 1'b0;
      v3_q       <= 1'b0;
      v4_q       <= 1'b0;
      v5_q       <= 1'b0;
      prev_pos_q <= 1'b0;
      bin_q      <= '0;
      done_q     <= 1'b0;
    end else begin
      done_q <= 1'b0;
      if (start_i && !busy_o) begin
        issue_q  <= 1'b1;
        j_q      <= '0;
        bins64_q <= bins64_i;
        bin_q    <= '0;
      end else if (issue_q) begin
        j_q <= j_q + 1'b1;
        if (last_j) issue_q <= 1'b0;
      end
      v1_q <= issue_q;
      v2_q <= v1_q;
      v3_q <= v2_q;
      v4_q <= v3_q;
      v5_q <= v4_q;
      if (v5_q) begin
        prev_pos_q <= pos5_q;
        if (j5_q != 6'd0 && prev_pos_q && !pos5_q) bin_q <= j5_q;
        if (last5) done_q <= 1'b1;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (start_i && !busy_o) begin
      m10h_q <= m10_i[21:11];
      m01h_q <= m01_i[21:11];
      m10l_q <= {1'b0, m10_i[10:0]};
      m01l_q <= {1'b0, m01_i[10:0]};
    end
    j1_q <= j_q;
    if (bins64_q) begin
      c1_q <= kpa_tables_pkg::BinCos64[j_q];
      s1_q <= kpa_tables_pkg::BinSin64[j_q];
    end else begin
      c1_q <= kpa_tables_pkg::BinCos32[j_q[4:0]];
      s1_q <= kpa_tables_pkg::BinSin32[j_q[4:0]];
    end
    j2_q  <= j1_q;
    ch2_q <= 27'(c1_q * m01h_q);
    sh2_q <= 27'(s1_q * m10h_q);
    cl2_q <= 28'(c1_q * m01l_q);
    sl2_q <= 28'(s1_q * m10l_q);
    j3_q  <= j2_q;
    hi3_q <= 28'(ch2_q) - 28'(sh2_q);
    lo3_q <= 29'(cl2_q) - 29'(sl2_q);
    j4_q     <= j3_q;
    cross4_q <= (40'(hi3_q) <<< 11) + 40'(lo3_q);
    j5_q   <= j4_q;
    pos5_q <= !cross4_q[39] && (cross4_q != '0);
  end

  assign busy_o = issue_q || v1_q || v2_q || v3_q || v4_q || v5_q || done_q;
  assign done_o = done_q;
  assign bin_o  = bin_q;

`ifndef SYNTHESIS
  // The contract bound of the moments (s22, |m| < 2^21) that the products are sized for.
  a_m_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      start_i && !busy_o |-> (m10_i != 22'h200000 && m01_i != 22'h200000));
  a_bin_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      done_o |-> (bins64_q || bin_o < 6'd32));
`endif

endmodule
