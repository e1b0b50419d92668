// kpa_blur: ORB's 7x7 Gaussian blur (sigma 2) of one pyramid level, bit-exact, streaming.
//
// The RTL twin of hls/kpa_blur.h: ORB's float separable filter done exactly in integers on
// fixed grids. fl() (round to IEEE single, nearest-even) of a non-negative value on a grid
// finer than its ulp is "keep the 24 leading bits, round half to even" (round_keep/round_inc).
//   row:    r = 0; for i = 0..6: r = fl(r + p[x+i-3] * F_i)           grid 2^-27, r < 2^35
//   column: s = fl(r_0 * F_3); for k = 1..3: s = fl(s + fl(r_k + r_-k) * F_(3+k))
//                                                                      grid 2^-54, s < 2^62
//   out:    round half to even to an integer, saturate to 255
// with F_i = kpa_tables_pkg::BlurFloatGrid27[i] (the float kernel on the grid 2^-27, < 2^25).
//
// The level's pixels arrive in raster order, at most one a cycle, with gaps of any length and
// no back-pressure. The row pass runs on each pixel as it arrives (a 7-pixel window, seven
// products 8 x 25 bits from digit tables, each followed by an add and a rounding). Row values
// are kept for six lines in one RAM of 6 x 28 bits a column: a row value is 0 or lies in
// [F_0, 2^35), so it has at most 24 significant bits at bit positions 0..34 and is stored
// exactly as a 24-bit mantissa and a 4-bit shift (pack_row). The column pass then takes the
// seven row values of one column: centre product, three pair sums, their roundings, three
// products with add and rounding in series, and the final round to u8.
//
// Output: exactly the pixels 3 <= x < W-3, 3 <= y < H-3 (those whose 7x7 window needs no
// border reflection), each once, in raster order, at most one a cycle. Latency: the blurred
// pixel (x, y) leaves OutLatency = 42 cycles after the cycle in which pixel (x+3, y+3) was on
// pix_i. No flush is needed at the end of a level: the pipeline runs every cycle.
//
// frame_start_i resets the position and flushes the pipeline (a frame may end early). The
// next frame_start_i after a complete level must come no earlier than OutLatency cycles after
// its last pixel, or its last outputs would be flushed (asserted). Pixels after the level's
// W x H are an error (asserted; kpa_fast flags them as overrun).
//
// Timing: every product has its own register stages (column products from four registered
// 18x18 partial products, two registered sums, the product), every sum is registered before
// it is rounded, and every rounding takes two stages (leading-one smear over the few bit
// lengths a value can have and the round-half-even decision; then the add of one unit).
// Critical paths, kpa_blur alone on an ECP5-85F (docs/rtl.md, "Blur"): a register through an
// 18x18 multiplier block to a register (about 4.5 ns logic, 5 ns routing), and the rounding
// decision of the 62-bit column sums.
module kpa_blur #(
  parameter int unsigned MaxWidth = 1920
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        frame_start_i,  // one-cycle pulse before the level's first pixel
  input  logic [10:0] width_i,        // the level's size, 7..MaxWidth, 7..2047, taken at
  input  logic [10:0] height_i,       // frame_start_i
  input  logic        pix_valid_i,
  input  logic [7:0]  pix_i,
  output logic        out_valid_o,
  output logic [10:0] out_x_o,
  output logic [10:0] out_y_o,
  output logic [7:0]  out_pix_o
);

  localparam int unsigned CoordWidth = 11;
  localparam int unsigned AddrWidth  = $clog2(MaxWidth);
  localparam int unsigned CoefWidth  = 25;  // F_i < 2^25
  localparam int unsigned RowWidth   = 35;  // row values, grid 2^-27
  localparam int unsigned PackWidth  = 28;  // a row value as 4-bit shift + 24-bit mantissa
  localparam int unsigned PairWidth  = 36;  // r_k + r_-k
  localparam int unsigned ColWidth   = 62;  // column products and sums, grid 2^-54
  localparam int unsigned RowMinLen  = 24;  // bits of a non-zero row value or pair, at least
  localparam int unsigned ColMinLen  = 47;  // bits of a non-zero column value, at least
  localparam int unsigned RowStages  = 22;  // window (stage 0) to r_6 (stage 22)
  localparam int unsigned ColStages  = 18;  // after the RAM read to the output register
  localparam int unsigned OutLatency = 42;  // pixel on pix_i to its output on out_*_o

  // The Gaussian kernel on the grid 2^-27, from the generated table package.
  localparam logic [CoefWidth-1:0] Coef0 = CoefWidth'(kpa_tables_pkg::BlurFloatGrid27[0]);
  localparam logic [CoefWidth-1:0] Coef1 = CoefWidth'(kpa_tables_pkg::BlurFloatGrid27[1]);
  localparam logic [CoefWidth-1:0] Coef2 = CoefWidth'(kpa_tables_pkg::BlurFloatGrid27[2]);
  localparam logic [CoefWidth-1:0] Coef3 = CoefWidth'(kpa_tables_pkg::BlurFloatGrid27[3]);
  localparam logic [CoefWidth-1:0] Coef4 = CoefWidth'(kpa_tables_pkg::BlurFloatGrid27[4]);
  localparam logic [CoefWidth-1:0] Coef5 = CoefWidth'(kpa_tables_pkg::BlurFloatGrid27[5]);
  localparam logic [CoefWidth-1:0] Coef6 = CoefWidth'(kpa_tables_pkg::BlurFloatGrid27[6]);
  localparam logic [7*CoefWidth-1:0] Coefs = {Coef6, Coef5, Coef4, Coef3, Coef2, Coef1, Coef0};

  // fl(v) for v >= 0 on a fixed grid: keep the 24 leading bits of v, round half to even, in
  // two pipeline stages: round_keep and round_inc (the kept bits, and one unit of the lowest
  // kept bit when rounding up, else 0), registered; then their sum. smear has every bit set
  // from the leading one of v down; low marks the bits below the 24 kept ones, half the
  // highest of them, unit the lowest kept bit. No shifter: the masks come from the smear. A
  // carry out of the top in the sum keeps the value exact (it is then 2^len).
  //
  // min_len: every value rounded is 0 or has at least min_len bits (asserted), since every
  // non-zero term is at least F_0 = 9416625 > 2^23 on the row grid and at least F_0^2 > 2^46
  // on the column grid. The smear below bit min_len-1 is then "v != 0", so the leading-one
  // search spans only the top bits (13 for row values and pairs, 16 for column values).
  function automatic logic [63:0] smear_of(input logic [63:0] v, input int unsigned min_len);
    logic [63:0] m;
    m = v >> (min_len - 1);
    m = m | (m >> 1);
    m = m | (m >> 2);
    m = m | (m >> 4);
    m = m | (m >> 8);
    m = m | (m >> 16);
    m = m | (m >> 32);
    smear_of = (m << (min_len - 1)) | ((m != '0) ? ((64'd1 << (min_len - 1)) - 64'd1) : '0);
  endfunction

  function automatic logic [63:0] round_keep(input logic [63:0] v, input int unsigned min_len);
    round_keep = v & ~(smear_of(v, min_len) >> 24);
  endfunction

  function automatic logic [63:0] round_inc(input logic [63:0] v, input int unsigned min_len);
    logic [63:0] smear, low, half, unit;
    smear = smear_of(v, min_len);
    low   = smear >> 24;
    half  = low & ~(low >> 1);
    unit  = (smear >> 23) & ~low;
    if ((|(v & half)) && ((|(v & (low >> 1))) || (|(v & unit)))) round_inc = unit;
    else round_inc = '0;
  endfunction

  // v is 0 or has at least min_len bits (the precondition of smear_of).
  function automatic logic in_range(input logic [63:0] v, input int unsigned min_len);
    in_range = (v == '0) || ((v >> (min_len - 1)) != '0);
  endfunction

  // d * f for a 4-bit digit d and a constant f: a table of 16 constants.
  function automatic logic [28:0] digit_times(input logic [3:0] d, input logic [24:0] f);
    digit_times = '0;
    for (int v = 0; v < 16; v++) begin
      if (d == 4'(v)) digit_times = 29'(f) * 29'(v);
    end
  endfunction

  // A row value (at most 24 significant bits, below 2^35) as {shift, mantissa}, exactly.
  function automatic logic [PackWidth-1:0] pack_row(input logic [RowWidth-1:0] v);
    logic [3:0] e;
    e = 4'd0;
    for (int b = 24; b < int'(RowWidth); b++) begin
      if (v[b]) e = 4'(b - 23);
    end
    pack_row = {e, 24'(v >> e)};
  endfunction

  function automatic logic [RowWidth-1:0] unpack_row(input logic [PackWidth-1:0] p);
    unpack_row = RowWidth'(p[23:0]) << p[27:24];
  endfunction

  // ------------------------------------------------------------------------------------------
  // Position of the arriving pixel and the 7-pixel row window (stage 0).
  // ------------------------------------------------------------------------------------------
  logic [CoordWidth-1:0] h_q, x_q, y_q;
  logic [CoordWidth-1:0] x_last_q;   // W-1, the last column
  logic [CoordWidth-1:0] ix_last_q;  // W-4, the last output column
  logic                  done;       // the level's W x H pixels have arrived (or before a frame)
  logic                  pix_take;

  assign done     = (y_q == h_q);
  assign pix_take = pix_valid_i && !done && !frame_start_i;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      x_last_q  <= '0;
      ix_last_q <= '0;
      h_q       <= '0;
      x_q       <= '0;
      y_q       <= '0;
    end else if (frame_start_i) begin
      x_last_q  <= width_i - CoordWidth'(1);
      ix_last_q <= width_i - CoordWidth'(4);
      h_q       <= height_i;
      x_q       <= '0;
      y_q       <= '0;
    end else if (pix_take) begin
      if (x_q == x_last_q) begin
        x_q <= '0;
        y_q <= y_q + 1'b1;
      end else begin
        x_q <= x_q + 1'b1;
      end
    end
  end

  // win_q[0][8i +: 8] is pixel x-6+i of the newest pixel x: the taps of row value x-3.
  logic [55:0]          win_q [18];  // win_q[k]: the window of stage k
  logic [RowStages:0]   rv_q;        // rv_q[k]: stage k holds a row value to compute

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) rv_q <= '0;
    else if (frame_start_i) rv_q <= '0;
    else rv_q <= {rv_q[RowStages-1:0], pix_take && (x_q >= CoordWidth'(6))};
  end

  always_ff @(posedge clk_i) begin
    if (pix_take) win_q[0] <= {pix_i, win_q[0][55:8]};
    for (int k = 1; k < 18; k++) win_q[k] <= win_q[k-1];
  end

  // ------------------------------------------------------------------------------------------
  // Row pass (stages 1..22). A product pixel * F_i takes two stages and no multiplier block:
  // the two 4-bit digits of the pixel times F_i from 16-entry tables (one LUT4 a result bit),
  // then their sum. Tap 0: product at stage 2, rounding at 3 and 4 (r_0). Tap i >= 1: product
  // at stage 3i+1, sum r_(i-1) + product at 3i+2, rounding at 3i+3 and 3i+4.
  // ------------------------------------------------------------------------------------------
  logic [28:0]         pp_lo_q [7];   // pixel i [3:0] * F_i
  logic [28:0]         pp_hi_q [7];   // pixel i [7:4] * F_i
  logic [32:0]         prod_q [7];    // pixel i * F_i (8 x 25 bits)
  logic [RowWidth:0]   sum_q  [1:6];  // r_(i-1) + product, one carry bit (asserted 0)
  logic [RowWidth-1:0] keep_q [7];    // first rounding stage: kept bits
  logic [RowWidth-1:0] inc_q  [7];    // first rounding stage: increment
  logic [RowWidth-1:0] row_q  [7];    // r_i

  always_ff @(posedge clk_i) begin
    pp_lo_q[0] <= digit_times(win_q[0][3:0], Coef0);
    pp_hi_q[0] <= digit_times(win_q[0][7:4], Coef0);
    for (int i = 1; i < 7; i++) begin
      pp_lo_q[i] <= digit_times(win_q[3*i-1][8*i +: 4], Coefs[CoefWidth*i +: CoefWidth]);
      pp_hi_q[i] <= digit_times(win_q[3*i-1][8*i+4 +: 4], Coefs[CoefWidth*i +: CoefWidth]);
    end
    for (int i = 0; i < 7; i++) prod_q[i] <= 33'(pp_lo_q[i]) + (33'(pp_hi_q[i]) << 4);
    keep_q[0] <= RowWidth'(round_keep(64'(prod_q[0]), RowMinLen));
    inc_q[0]  <= RowWidth'(round_inc(64'(prod_q[0]), RowMinLen));
    for (int i = 1; i < 7; i++) begin
      sum_q[i]  <= (RowWidth + 1)'(row_q[i-1]) + (RowWidth + 1)'(prod_q[i]);
      keep_q[i] <= RowWidth'(round_keep(64'(sum_q[i][RowWidth-1:0]), RowMinLen));
      inc_q[i]  <= RowWidth'(round_inc(64'(sum_q[i][RowWidth-1:0]), RowMinLen));
    end
    for (int i = 0; i < 7; i++) row_q[i] <= keep_q[i] + inc_q[i];
  end

  // ------------------------------------------------------------------------------------------
  // Six lines of row values (stage 22 reads, stage 23 writes back shifted).
  // ------------------------------------------------------------------------------------------
  logic [CoordWidth-1:0] cx_q, ry_q;  // column and row of the row value at stage 22
  logic                  l_valid_q, l_col_q;
  logic [AddrWidth-1:0]  l_addr_q;
  logic [RowWidth-1:0]   l_new_q;
  logic [6*PackWidth-1:0] line_rdata;  // rows y-6 (bits 27:0) .. y-1 of column x

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      cx_q      <= '0;
      ry_q      <= '0;
      l_valid_q <= 1'b0;
      l_col_q   <= 1'b0;
    end else if (frame_start_i) begin
      cx_q      <= CoordWidth'(3);
      ry_q      <= '0;
      l_valid_q <= 1'b0;
      l_col_q   <= 1'b0;
    end else begin
      l_valid_q <= rv_q[RowStages];
      // The window of the output row ry-3 is complete from row 6 on.
      l_col_q   <= rv_q[RowStages] && (ry_q >= CoordWidth'(6));
      if (rv_q[RowStages]) begin
        if (cx_q == ix_last_q) begin
          cx_q <= CoordWidth'(3);
          ry_q <= ry_q + 1'b1;
        end else begin
          cx_q <= cx_q + 1'b1;
        end
      end
    end
  end

  always_ff @(posedge clk_i) begin
    l_addr_q <= cx_q[AddrWidth-1:0];
    l_new_q  <= row_q[6];
  end

  // Read at stage 22, write at stage 23: the next access to a column is a line (>= 7 row
  // values) later, so the read-modify-write needs no bypass.
  kpa_ram #(.Width(6 * PackWidth), .Depth(MaxWidth)) u_row_lines (
    .clk_i,
    .we_i   (l_valid_q),
    .waddr_i(l_addr_q),
    .wdata_i({pack_row(l_new_q), line_rdata[6*PackWidth-1:PackWidth]}),
    .re_i   (rv_q[RowStages]),
    .raddr_i(cx_q[AddrWidth-1:0]),
    .rdata_o(line_rdata)
  );

  // ------------------------------------------------------------------------------------------
  // Column pass, stages c1..c18 (cv_q[k] valid at stage ck). Every rounding takes two stages;
  // every product x * F_(3+n) (x < 2^36) three: four partial products of at most 18 x 18 bits
  // (one multiplier each), two sums, the product.
  //   c1  the RAM word and the new row value registered
  //   c2  the six stored row values unpacked: col_q[0..6] = r_-3 .. r_3
  //   c3..c5   centre product r_0 * F_3          c3  pair sums r_k + r_-k; c4, c5 rounded
  //   c6, c7   s = fl(centre product)            c6..c8   product pair_1 * F_4
  //   c9 sum, c10, c11 s = fl(sum)               c9..c11  product pair_2 * F_5
  //   c12 sum, c13, c14 s = fl(sum)              c12..c14 product pair_3 * F_6
  //   c15 sum, c16, c17 s = fl(sum)
  //   c18 round half to even to u8, saturate
  // ------------------------------------------------------------------------------------------
  logic [ColStages:1]     cv_q;
  logic [6*PackWidth-1:0] c1_word_q;
  logic [RowWidth-1:0]    c1_new_q;
  logic [RowWidth-1:0]    col_q [7];
  logic [PairWidth-1:0]   c3_pair_q [1:3];
  logic [PairWidth-1:0]   c4_pkeep_q [1:3], c4_pinc_q [1:3];
  logic [PairWidth-1:0]   c5_pair_q [1:3];      // rounded pairs
  logic [PairWidth-1:0]   pair2_q [6:8];        // pair_2 carried to its product (from c8)
  logic [PairWidth-1:0]   pair3_q [6:11];       // pair_3 carried to its product (from c11)
  logic [PairWidth-1:0]   mul_x [4];            // multiplicand of product n
  logic [35:0]            mul_pp_q [4][4];      // x_lo F_lo, x_lo F_hi, x_hi F_lo, x_hi F_hi
  logic [53:0]            mul_lo_q [4], mul_hi_q [4];
  logic [ColWidth-1:0]    mul_q [4];            // product n at c5, c8, c11, c14
  logic [ColWidth-1:0]    c6_keep_q, c6_inc_q, c10_keep_q, c10_inc_q, c13_keep_q, c13_inc_q,
                          c16_keep_q, c16_inc_q;
  logic [ColWidth-1:0]    c7_s_q, c8_s_q, c11_s_q, c14_s_q, c17_s_q;  // the running value
  logic [ColWidth:0]      c9_sum_q, c12_sum_q, c15_sum_q;  // one carry bit (asserted 0)
  logic [7:0]             pix_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) cv_q <= '0;
    else if (frame_start_i) cv_q <= '0;
    else cv_q <= {cv_q[ColStages-1:1], l_col_q};
  end

  assign mul_x[0] = PairWidth'(col_q[3]);
  assign mul_x[1] = c5_pair_q[1];
  assign mul_x[2] = pair2_q[8];
  assign mul_x[3] = pair3_q[11];

  always_ff @(posedge clk_i) begin
    for (int n = 0; n < 4; n++) begin
      mul_pp_q[n][0] <= 36'(mul_x[n][17:0]) * 36'(Coefs[CoefWidth*(3+n) +: 18]);
      mul_pp_q[n][1] <= 36'(mul_x[n][17:0]) * 36'(Coefs[CoefWidth*(3+n)+18 +: 7]);
      mul_pp_q[n][2] <= 36'(mul_x[n][35:18]) * 36'(Coefs[CoefWidth*(3+n) +: 18]);
      mul_pp_q[n][3] <= 36'(mul_x[n][35:18]) * 36'(Coefs[CoefWidth*(3+n)+18 +: 7]);
      mul_lo_q[n] <= 54'(mul_pp_q[n][0]) + (54'(mul_pp_q[n][1]) << 18);
      mul_hi_q[n] <= 54'(mul_pp_q[n][2]) + (54'(mul_pp_q[n][3]) << 18);
      mul_q[n]    <= ColWidth'(mul_lo_q[n]) + (ColWidth'(mul_hi_q[n]) << 18);
    end
  end

  always_ff @(posedge clk_i) begin
    // c1
    c1_word_q <= line_rdata;
    c1_new_q  <= l_new_q;
    // c2
    for (int j = 0; j < 6; j++) col_q[j] <= unpack_row(c1_word_q[PackWidth*j +: PackWidth]);
    col_q[6] <= c1_new_q;
    // c3 .. c5: pairs
    for (int k = 1; k <= 3; k++) begin
      c3_pair_q[k]  <= PairWidth'(col_q[3+k]) + PairWidth'(col_q[3-k]);
      c4_pkeep_q[k] <= PairWidth'(round_keep(64'(c3_pair_q[k]), RowMinLen));
      c4_pinc_q[k]  <= PairWidth'(round_inc(64'(c3_pair_q[k]), RowMinLen));
      c5_pair_q[k]  <= c4_pkeep_q[k] + c4_pinc_q[k];
    end
    // pairs 2 and 3 wait for their products
    pair2_q[6] <= c5_pair_q[2];
    pair3_q[6] <= c5_pair_q[3];
    for (int t = 7; t <= 8; t++) pair2_q[t] <= pair2_q[t-1];
    for (int t = 7; t <= 11; t++) pair3_q[t] <= pair3_q[t-1];
    // c6, c7: s = fl(centre product), waits at c8 for product 1
    c6_keep_q  <= ColWidth'(round_keep(64'(mul_q[0]), ColMinLen));
    c6_inc_q   <= ColWidth'(round_inc(64'(mul_q[0]), ColMinLen));
    c7_s_q     <= c6_keep_q + c6_inc_q;
    c8_s_q     <= c7_s_q;
    // c9 .. c11: tap pair_1
    c9_sum_q   <= (ColWidth + 1)'(c8_s_q) + (ColWidth + 1)'(mul_q[1]);
    c10_keep_q <= ColWidth'(round_keep(64'(c9_sum_q[ColWidth-1:0]), ColMinLen));
    c10_inc_q  <= ColWidth'(round_inc(64'(c9_sum_q[ColWidth-1:0]), ColMinLen));
    c11_s_q    <= c10_keep_q + c10_inc_q;
    // c12 .. c14: tap pair_2
    c12_sum_q  <= (ColWidth + 1)'(c11_s_q) + (ColWidth + 1)'(mul_q[2]);
    c13_keep_q <= ColWidth'(round_keep(64'(c12_sum_q[ColWidth-1:0]), ColMinLen));
    c13_inc_q  <= ColWidth'(round_inc(64'(c12_sum_q[ColWidth-1:0]), ColMinLen));
    c14_s_q    <= c13_keep_q + c13_inc_q;
    // c15 .. c17: tap pair_3
    c15_sum_q  <= (ColWidth + 1)'(c14_s_q) + (ColWidth + 1)'(mul_q[3]);
    c16_keep_q <= ColWidth'(round_keep(64'(c15_sum_q[ColWidth-1:0]), ColMinLen));
    c16_inc_q  <= ColWidth'(round_inc(64'(c15_sum_q[ColWidth-1:0]), ColMinLen));
    c17_s_q    <= c16_keep_q + c16_inc_q;
    // c18: q = s >> 54 rounded half to even; s < 2^62 so q <= 256
    pix_q <= round_u8(c17_s_q);
  end

  function automatic logic [7:0] round_u8(input logic [ColWidth-1:0] s);
    logic [8:0] q;
    logic       up;
    up = s[53] && ((|s[52:0]) || s[54]);
    q  = {1'b0, s[61:54]} + 9'(up);
    round_u8 = q[8] ? 8'hff : q[7:0];
  endfunction

  // ------------------------------------------------------------------------------------------
  // Output position: the interior in raster order.
  // ------------------------------------------------------------------------------------------
  logic [CoordWidth-1:0] ox_q, oy_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      ox_q <= CoordWidth'(3);
      oy_q <= CoordWidth'(3);
    end else if (frame_start_i) begin
      ox_q <= CoordWidth'(3);
      oy_q <= CoordWidth'(3);
    end else if (cv_q[ColStages]) begin
      if (ox_q == ix_last_q) begin
        ox_q <= CoordWidth'(3);
        oy_q <= oy_q + 1'b1;
      end else begin
        ox_q <= ox_q + 1'b1;
      end
    end
  end

  assign out_valid_o = cv_q[ColStages];
  assign out_x_o     = ox_q;
  assign out_y_o     = oy_q;
  assign out_pix_o   = pix_q;

`ifndef SYNTHESIS
  // Level sizes inside the unit's range.
  a_size: assert property (@(posedge clk_i) disable iff (!rst_ni)
      frame_start_i |-> width_i >= CoordWidth'(7) && int'(width_i) <= int'(MaxWidth) &&
                        height_i >= CoordWidth'(7));
  // No pixel after the level's W x H (line lengths and level size as programmed).
  a_no_overrun: assert property (@(posedge clk_i) disable iff (!rst_ni)
      pix_valid_i && !frame_start_i |-> !done);
  // A new level does not flush the outputs of a complete one: only the output register may
  // still hold one of its pixels (it leaves in the frame_start_i cycle).
  a_drained: assert property (@(posedge clk_i) disable iff (!rst_ni)
      frame_start_i && done |-> rv_q == '0 && !l_valid_q && cv_q[ColStages-1:1] == '0);
  // The fixed-width sums never carry out (the bounds of the header comment).
  logic [6:1] row_carry;
  always_comb begin
    for (int i = 1; i < 7; i++) row_carry[i] = sum_q[i][RowWidth];
  end
  a_row_sum_bound: assert property (@(posedge clk_i) disable iff (!rst_ni) row_carry == '0);
  a_col_sum_bound: assert property (@(posedge clk_i) disable iff (!rst_ni)
      !c9_sum_q[ColWidth] && !c12_sum_q[ColWidth] && !c15_sum_q[ColWidth]);
  // Every value rounded is 0 or has at least its min_len bits (see smear_of).
  logic row_in_range, col_in_range;
  always_comb begin
    row_in_range = !rv_q[2] || in_range(64'(prod_q[0]), RowMinLen);
    for (int i = 1; i < 7; i++) begin
      if (rv_q[3*i+2] && !in_range(64'(sum_q[i]), RowMinLen)) row_in_range = 1'b0;
    end
    col_in_range = 1'b1;
    for (int k = 1; k <= 3; k++) begin
      if (cv_q[3] && !in_range(64'(c3_pair_q[k]), RowMinLen)) col_in_range = 1'b0;
    end
    if (cv_q[5] && !in_range(64'(mul_q[0]), ColMinLen)) col_in_range = 1'b0;
    if (cv_q[9] && !in_range(64'(c9_sum_q), ColMinLen)) col_in_range = 1'b0;
    if (cv_q[12] && !in_range(64'(c12_sum_q), ColMinLen)) col_in_range = 1'b0;
    if (cv_q[15] && !in_range(64'(c15_sum_q), ColMinLen)) col_in_range = 1'b0;
  end
  a_row_min_len: assert property (@(posedge clk_i) disable iff (!rst_ni) row_in_range);
  a_col_min_len: assert property (@(posedge clk_i) disable iff (!rst_ni) col_in_range);
  // Storing a row value as 28 bits is exact.
  a_pack_exact: assert property (@(posedge clk_i) disable iff (!rst_ni)
      l_valid_q |-> unpack_row(pack_row(l_new_q)) == l_new_q);
  // Outputs stay inside the interior of the level.
  a_out_inside: assert property (@(posedge clk_i) disable iff (!rst_ni)
      out_valid_o |-> ox_q <= ix_last_q && oy_q <= h_q - CoordWidth'(4));
  // OutLatency: an output leaves OutLatency cycles after the pixel that completed its window.
  logic [OutLatency-1:0] completed_q;  // completed_q[k]: a window was completed k+1 cycles ago
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) completed_q <= '0;
    else completed_q <= {completed_q[OutLatency-2:0],
                         pix_take && x_q >= CoordWidth'(6) && y_q >= CoordWidth'(6)};
  end
  a_latency: assert property (@(posedge clk_i) disable iff (!rst_ni)
      out_valid_o |-> completed_q[OutLatency-1]);
`endif

endmodule
