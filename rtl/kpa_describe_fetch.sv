// kpa_describe_fetch: the memory side of the describe engine. For one job it requests the
// rows of the 43x43 raw window around the keypoint from the level image, sums ORB's
// intensity-centroid moments over the circular patch (radius 15, inside the window) as the
// words arrive, and writes the raw window words into the raw window memory (which
// kpa_describe_blur blurs into the 37x37 descriptor window).
//
// Requests: one a row, 6 or 7 aligned 64-bit words covering exactly the row's bytes: row r
// (r = 0..42) of line y-21+r the bytes x-21..x+21: 43 requests a job. The row addresses walk
// by the stride from one product y * stride a job, made by shifts and adds over 11 cycles (a
// job takes some 1,900 cycles of the engine's blur: a multiplier block would idle).
//
// The data are never back-pressured (rd_data_ready_o is always 1): every word is consumed the
// cycle it arrives, so there is room for any number of outstanding words. A FIFO of MetaDepth
// entries remembers what each outstanding request is for (row, alignment, patch half-width);
// it bounds the requests in flight.
//
// Moments: rows r = 6..36 hold the patch rows v = r - 21 = -15..15. Word k of a row holds the
// bytes at positions p = 8k + i (i = 0..7) from the word-aligned row start; byte p is inside
// the patch iff a + 21 - h <= p <= a + 21 + h (a = row start mod 8, h = PatchHalfWidth[|v|])
// and sits at column u = p - a - 21. With S = the sum of the word's inside bytes and
// T = sum of i * I_i over them, the word adds (8k - a - 21) * S + T to m10 and v * S to m01:
// two small products a word, pipelined over 6 stages (mask, two adder levels, products, sum,
// accumulate).
//
// Raw window: word k of row r, counted from the word that holds column x-21 (the row's first
// pixel), goes to raw window memory word bank * 512 + 8r + k as it is (kpa_describe_blur
// addresses the row's bytes from its alignment).
module kpa_describe_fetch #(
  parameter int unsigned MetaDepth = 32
) (
  input  logic         clk_i,
  input  logic         rst_ni,
  // Job (x, y at least 31 from every level border).
  input  logic         job_valid_i,
  output logic         job_ready_o,
  input  logic [10:0]  job_x_i,
  input  logic [10:0]  job_y_i,
  input  logic [10:0]  job_stride_i,
  input  logic [63:0]  job_image_addr_i,
  input  logic         job_bank_i,
  // Memory reads.
  output logic         rd_req_valid_o,
  input  logic         rd_req_ready_i,
  output logic [63:0]  rd_req_addr_o,
  output logic [3:0]   rd_req_beats_o,
  input  logic         rd_data_valid_i,
  output logic         rd_data_ready_o,
  input  logic [63:0]  rd_data_i,
  // Window memory writes.
  output logic         win_we_o,
  output logic [9:0]   win_waddr_o,
  output logic [63:0]  win_wdata_o,
  // Results: one pulse each a job, in job order.
  output logic         moments_valid_o,
  output logic         moments_bank_o,
  output logic [21:0]  m10_o,  // s22
  output logic [21:0]  m01_o,
  output logic         window_valid_o,  // the job's last raw window word is written this cycle
  output logic         window_bank_o
);

  localparam int unsigned HalfPatch = 15;
  localparam int unsigned Radius = 18;     // kPatternRadius: the blurred window's half side
  localparam int unsigned RawRadius = 21;  // Radius + the blur's 3: the raw window's half side

  // ------------------------------------------------------------------------------------------
  // Request side.
  // ------------------------------------------------------------------------------------------
  typedef enum logic [2:0] {RIdle, RMul, ROff, RAddr, RReq} rstate_e;

  // What an outstanding request is for.
  typedef struct packed {
    logic       mom;    // a patch row (r = 6..36): its words add to the moments
    logic       pend;   // the last patch row (r = 36)
    logic       last;   // the last row of the job (r = 42)
    logic       bank;
    logic [2:0] beats;  // 6 or 7
    logic [2:0] align;  // first byte's address mod 8
    logic [3:0] half;   // patch row half-width h
    logic [5:0] row;    // r
  } meta_t;
  localparam int unsigned MetaWidth = 1 + 1 + 1 + 1 + 3 + 3 + 4 + 6;  // $bits(meta_t)

  rstate_e     rstate_q;
  logic [10:0] x_q, y_q, stride_q;
  logic [63:0] image_q;
  logic        bank_q;
  logic [21:0] prod_q;         // y * stride, summed in RMul
  logic [21:0] mcand_q;        // stride << i in RMul's step i
  logic [10:0] mplier_q;       // y >> i
  logic [3:0]  mstep_q;        // RMul's step i = 0..10
  logic [15:0] s21_q;          // 21 * stride
  logic [10:0] xw_q;           // x - 21
  logic [23:0] offw_q;         // byte offset of row 0's first pixel
  logic [63:0] wst_q;          // address of the current row's first pixel
  logic [5:0]  row_q;
  logic        req_valid_q;
  logic [63:0] req_addr_q;
  logic [3:0]  req_beats_q;

  logic        meta_in_ready, meta_valid, meta_pop;
  meta_t       meta_in, meta;
  logic        load;
  logic        mom_q;      // row row_q is a patch row
  logic [3:0]  half_q;     // its h
  logic [5:0]  wspan;      // a row's align + 42
  logic [5:0]  row_next;
  logic [5:0]  absv_next;  // |v| of row row_q + 1

  assign row_next  = row_q + 1'b1;
  assign absv_next = (row_next < 6'(RawRadius)) ? 6'(RawRadius) - row_next :
                                                  row_next - 6'(RawRadius);
  assign wspan     = 6'(wst_q[2:0]) + 6'(2 * RawRadius);
  assign load      = (rstate_q == RReq) && (!req_valid_q || rd_req_ready_i) && meta_in_ready;

  always_comb begin
    meta_in       = '0;
    meta_in.mom   = mom_q;
    meta_in.pend  = (row_q == 6'(RawRadius + HalfPatch));
    meta_in.last  = (row_q == 6'(2 * RawRadius));
    meta_in.bank  = bank_q;
    meta_in.beats = 3'(wspan >> 3) + 3'd1;
    meta_in.align = wst_q[2:0];
    meta_in.half  = half_q;
    meta_in.row   = row_q;
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      rstate_q    <= RIdle;
      req_valid_q <= 1'b0;
      row_q       <= '0;
      mstep_q     <= '0;
    end else begin
      if (load) req_valid_q <= 1'b1;
      else if (rd_req_ready_i) req_valid_q <= 1'b0;
      unique case (rstate_q)
        RIdle: if (job_valid_i) begin
          rstate_q <= RMul;
          mstep_q  <= '0;
        end
        RMul: begin
          mstep_q <= mstep_q + 1'b1;
          if (mstep_q == 4'd10) rstate_q <= ROff;
        end
        ROff:  rstate_q <= RAddr;
        RAddr: begin
          rstate_q <= RReq;
          row_q    <= '0;
        end
        RReq: if (load) begin
          if (row_q == 6'(2 * RawRadius)) rstate_q <= RIdle;
          else row_q <= row_next;
        end
        default: rstate_q <= RIdle;
      endcase
    end
  end

  always_ff @(posedge clk_i) begin
    if (rstate_q == RIdle && job_valid_i) begin
      x_q      <= job_x_i;
      y_q      <= job_y_i;
      stride_q <= job_stride_i;
      image_q  <= job_image_addr_i;
      bank_q   <= job_bank_i;
      prod_q   <= '0;
      mcand_q  <= 22'(job_stride_i);
      mplier_q <= job_y_i;
    end else if (rstate_q == RMul) begin
      if (mplier_q[0]) prod_q <= prod_q + mcand_q;
      mcand_q  <= {mcand_q[20:0], 1'b0};
      mplier_q <= {1'b0, mplier_q[10:1]};
    end
    // RMul: y * stride (above), 21 * stride = 16s + 4s + s, x - 21. ROff: (y - 21) * stride +
    // x - 21.
    s21_q  <= {1'b0, stride_q, 4'b0} + 16'({stride_q, 2'b0}) + 16'(stride_q);
    xw_q   <= x_q - 11'(RawRadius);
    offw_q <= 24'(prod_q) + 24'(xw_q) - 24'(s21_q);
    if (rstate_q == RAddr) begin
      wst_q  <= image_q + 64'(offw_q);
      mom_q  <= 1'b0;  // row 0 is 21 from the centre
      half_q <= '0;
    end else if (load) begin
      wst_q  <= wst_q + 64'(stride_q);
      mom_q  <= absv_next <= 6'(HalfPatch);
      half_q <= (absv_next <= 6'(HalfPatch)) ?
                4'(kpa_tables_pkg::PatchHalfWidth[4'(absv_next)]) : '0;
    end
    if (load) begin
      req_addr_q  <= {wst_q[63:3], 3'b0};
      req_beats_q <= 4'(meta_in.beats);
    end
  end

  assign job_ready_o    = (rstate_q == RIdle);
  assign rd_req_valid_o = req_valid_q;
  assign rd_req_addr_o  = req_addr_q;
  assign rd_req_beats_o = req_beats_q;

  // The metadata enters the FIFO when the request is loaded, before its handshake: its words
  // cannot arrive earlier, and the FIFO then also counts the request on the port.
  kpa_fifo #(.Width(MetaWidth), .Depth(MetaDepth)) u_meta (
    .clk_i,
    .rst_ni,
    .in_valid_i (load),
    .in_ready_o (meta_in_ready),
    .in_data_i  (meta_in),
    .out_valid_o(meta_valid),
    .out_ready_i(meta_pop),
    .out_data_o (meta),
    /* verilator lint_off PINCONNECTEMPTY */
    .usage_o    ()
    /* verilator lint_on PINCONNECTEMPTY */
  );

  // ------------------------------------------------------------------------------------------
  // Data side.
  // ------------------------------------------------------------------------------------------
  logic [2:0] beat_q;
  logic       last_beat;

  assign rd_data_ready_o = 1'b1;
  assign last_beat       = (beat_q == meta.beats - 3'd1);
  assign meta_pop        = rd_data_valid_i && last_beat;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) beat_q <= '0;
    else if (rd_data_valid_i) beat_q <= last_beat ? 3'd0 : beat_q + 1'b1;
  end

  // Stage 1: the word and what it is.
  logic        d1_patch_q, d1_win_q, d1_pend_q, d1_wend_q;
  logic [63:0] d1_data_q;
  logic [2:0]  d1_beat_q;
  logic        d1_bank_q;
  logic [2:0]  d1_align_q;
  logic [3:0]  d1_half_q;
  logic [5:0]  d1_row_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      d1_patch_q <= 1'b0;
      d1_win_q   <= 1'b0;
      d1_pend_q  <= 1'b0;
      d1_wend_q  <= 1'b0;
    end else begin
      d1_patch_q <= rd_data_valid_i && meta.mom;
      d1_win_q   <= rd_data_valid_i;
      d1_pend_q  <= rd_data_valid_i && meta.pend && last_beat;
      d1_wend_q  <= rd_data_valid_i && meta.last && last_beat;
    end
  end

  always_ff @(posedge clk_i) begin
    d1_data_q <= rd_data_i;
    d1_beat_q <= beat_q;
    d1_bank_q  <= meta.bank;
    d1_align_q <= meta.align;
    d1_half_q  <= meta.half;
    d1_row_q   <= meta.row;
  end

  assign win_we_o       = d1_win_q;
  assign win_waddr_o    = {d1_bank_q, d1_row_q, d1_beat_q};
  assign win_wdata_o    = d1_data_q;
  assign window_valid_o = d1_wend_q;
  assign window_bank_o  = d1_bank_q;

  // Stage 2: the bytes inside the patch, the column of byte 0, the row.
  logic              d2_v_q, d2_end_q, d2_bank_q;
  logic [7:0]        d2_byte_q [8];
  logic signed [7:0] d2_u0_q;  // 8k - a - 21
  logic signed [5:0] d2_v0_q;  // v

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      d2_v_q   <= 1'b0;
      d2_end_q <= 1'b0;
    end else begin
      d2_v_q   <= d1_patch_q;
      d2_end_q <= d1_pend_q;
    end
  end

  logic [5:0] lo_pos, hi_pos;
  assign lo_pos = 6'(d1_align_q) + 6'(RawRadius) - 6'(d1_half_q);
  assign hi_pos = 6'(d1_align_q) + 6'(RawRadius) + 6'(d1_half_q);

  for (genvar i = 0; i < 8; i++) begin : g_mask
    logic [5:0] p;
    assign p = {d1_beat_q, 3'(i)};
    always_ff @(posedge clk_i) begin
      d2_byte_q[i] <= (p >= lo_pos && p <= hi_pos) ? d1_data_q[8 * i +: 8] : 8'd0;
    end
  end

  always_ff @(posedge clk_i) begin
    d2_bank_q <= d1_bank_q;
    d2_u0_q   <= $signed({2'b0, d1_beat_q, 3'b0}) - $signed(8'(d1_align_q)) -
                 $signed(8'(RawRadius));
    d2_v0_q   <= $signed(d1_row_q) - 6'sd21;
  end

  // Stage 3: half sums. S = sum I_i, T = sum i * I_i = tA + tB + 4 * sB with
  // tA = b1 + 2 b2 + 3 b3, tB = b5 + 2 b6 + 3 b7 (relative to byte 4), sB = b4 + .. + b7.
  logic              d3_v_q, d3_end_q, d3_bank_q;
  logic [9:0]        d3_sa_q, d3_sb_q;
  logic [10:0]       d3_ta_q, d3_tb_q;
  logic signed [7:0] d3_u0_q;
  logic signed [5:0] d3_v0_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      d3_v_q   <= 1'b0;
      d3_end_q <= 1'b0;
    end else begin
      d3_v_q   <= d2_v_q;
      d3_end_q <= d2_end_q;
    end
  end

  always_ff @(posedge clk_i) begin
    d3_sa_q <= (10'(d2_byte_q[0]) + 10'(d2_byte_q[1])) + (10'(d2_byte_q[2]) + 10'(d2_byte_q[3]));
    d3_sb_q <= (10'(d2_byte_q[4]) + 10'(d2_byte_q[5])) + (10'(d2_byte_q[6]) + 10'(d2_byte_q[7]));
    d3_ta_q <= (11'(d2_byte_q[1]) + 11'(d2_byte_q[3])) +
               ((11'(d2_byte_q[2]) + 11'(d2_byte_q[3])) << 1);
    d3_tb_q <= (11'(d2_byte_q[5]) + 11'(d2_byte_q[7])) +
               ((11'(d2_byte_q[6]) + 11'(d2_byte_q[7])) << 1);
    d3_bank_q <= d2_bank_q;
    d3_u0_q   <= d2_u0_q;
    d3_v0_q   <= d2_v0_q;
  end

  // Stage 4: S and T.
  logic              d4_v_q, d4_end_q, d4_bank_q;
  logic [10:0]       d4_s_q;
  logic [12:0]       d4_t_q;
  logic signed [7:0] d4_u0_q;
  logic signed [5:0] d4_v0_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      d4_v_q   <= 1'b0;
      d4_end_q <= 1'b0;
    end else begin
      d4_v_q   <= d3_v_q;
      d4_end_q <= d3_end_q;
    end
  end

  always_ff @(posedge clk_i) begin
    d4_s_q    <= 11'(d3_sa_q) + 11'(d3_sb_q);
    d4_t_q    <= 13'(d3_ta_q) + 13'(d3_tb_q) + {1'b0, d3_sb_q, 2'b0};
    d4_bank_q <= d3_bank_q;
    d4_u0_q   <= d3_u0_q;
    d4_v0_q   <= d3_v0_q;
  end

  // Stage 5: the products (registered multiplier outputs).
  logic               d5_v_q, d5_end_q, d5_bank_q;
  logic signed [19:0] d5_p10_q;
  logic signed [16:0] d5_p01_q;
  logic [12:0]        d5_t_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      d5_v_q   <= 1'b0;
      d5_end_q <= 1'b0;
    end else begin
      d5_v_q   <= d4_v_q;
      d5_end_q <= d4_end_q;
    end
  end

  always_ff @(posedge clk_i) begin
    d5_p10_q  <= 20'(d4_u0_q * $signed({1'b0, d4_s_q}));
    d5_p01_q  <= 17'(d4_v0_q * $signed({1'b0, d4_s_q}));
    d5_t_q    <= d4_t_q;
    d5_bank_q <= d4_bank_q;
  end

  // Stage 6: the word's contributions.
  logic               d6_v_q, d6_end_q, d6_bank_q;
  logic signed [20:0] d6_q10_q;
  logic signed [16:0] d6_q01_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      d6_v_q   <= 1'b0;
      d6_end_q <= 1'b0;
    end else begin
      d6_v_q   <= d5_v_q;
      d6_end_q <= d5_end_q;
    end
  end

  always_ff @(posedge clk_i) begin
    d6_q10_q  <= 21'(d5_p10_q) + $signed({8'b0, d5_t_q});
    d6_q01_q  <= d5_p01_q;
    d6_bank_q <= d5_bank_q;
  end

  // Stage 7: accumulate; the job's last patch word hands the sums out and clears them.
  logic signed [23:0] acc10_q, acc01_q, sum10, sum01;
  logic               mom_valid_q, mom_bank_q;
  logic [21:0]        m10_q, m01_q;

  assign sum10 = acc10_q + 24'(d6_q10_q);
  assign sum01 = acc01_q + 24'(d6_q01_q);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      acc10_q     <= '0;
      acc01_q     <= '0;
      mom_valid_q <= 1'b0;
    end else begin
      mom_valid_q <= d6_v_q && d6_end_q;
      if (d6_v_q) begin
        acc10_q <= d6_end_q ? '0 : sum10;
        acc01_q <= d6_end_q ? '0 : sum01;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (d6_v_q && d6_end_q) begin
      m10_q      <= sum10[21:0];
      m01_q      <= sum01[21:0];
      mom_bank_q <= d6_bank_q;
    end
  end

  assign moments_valid_o = mom_valid_q;
  assign moments_bank_o  = mom_bank_q;
  assign m10_o           = m10_q;
  assign m01_o           = m01_q;

`ifndef SYNTHESIS
  if ($bits(meta_t) != MetaWidth) begin : g_meta_width
    $error("MetaWidth must be $bits(meta_t)");
  end
  // The blurred window is 37x37 around the keypoint.
  if (kpa_tables_pkg::RotatedPatternRadius > Radius) begin : g_radius
    $error("the rotated pattern must lie within the 37x37 window");
  end
  // Only words that were asked for arrive.
  a_data_expected: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rd_data_valid_i |-> meta_valid);
  a_req_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rd_req_valid_o && !rd_req_ready_i |=> rd_req_valid_o && $stable(rd_req_addr_o) &&
      $stable(rd_req_beats_o));
  a_beats_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rd_req_valid_o |-> (rd_req_beats_o >= 4'd1 && rd_req_beats_o <= 4'd7));
  // |m10|, |m01| < 2^21 (the contract bound the bin unit's products are sized for).
  a_moment_bound: assert property (@(posedge clk_i) disable iff (!rst_ni)
      d6_v_q && d6_end_q |-> (sum10 > -24'sd2097152 && sum10 < 24'sd2097152 &&
                              sum01 > -24'sd2097152 && sum01 < 24'sd2097152));
  // The keypoint is at least 31 pixels from the level's top and left borders.
  // RMul's shifts and adds made y * stride.
  a_prod: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rstate_q == ROff |-> prod_q == 22'(y_q) * 22'(stride_q));
  a_job_inside: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rstate_q == RIdle && job_valid_i |-> (job_x_i >= 11'd31 && job_y_i >= 11'd31 &&
                                             job_x_i + 11'd32 <= job_stride_i));
`endif

endmodule
