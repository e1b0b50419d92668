// kpa_describe_blur: ORB's 7x7 Gaussian of one keypoint's descriptor window, from the raw
// window memory to the blurred window memory of the describe engine.
//
// The raw window memory holds, for each bank, the 43 rows of the unblurred level image around
// the keypoint (lines y-21 .. y+21, columns x-21 .. x+21), row r (0..42) as the aligned 64-bit
// words it came in from memory, at words bank * 512 + 8r + k; its first pixel (column 0) at
// byte a_r of word 0, a_r = (align_i + r * stride_i) mod 8 (align_i: the address of row 0,
// column 0 mod 8; stride_i: the level's row stride mod 8).
//
// For a job it reads the 43 x 43 pixels in raster order, one a clock (a word read a clock,
// the byte selected from its register), into a kpa_blur of width 43 and height 43: the blur
// unit of the level pipeline, bit-exact with ORB's float filter, at a width that keeps its
// row-value lines in distributed RAM. kpa_blur gives exactly the 37 x 37 interior
// (3 <= x, y < 40), the pixels whose 7x7 window needs no border reflection, which are the
// blurred pixels (x-18+j, y-18+i) of the keypoint's window: ORB blurs the whole level with
// BORDER_REFLECT_101, and for a keypoint at least 31 pixels from every border no pixel of its
// window is within 3 of one, so the window's values do not depend on the reflection.
//
// Out: blurred row i (0..36) at words bank * 256 + 6i + k (k = 0..4) of the blurred window
// memory, column j at byte j mod 8 of word j / 8 (the layout kpa_describe_brief reads), each
// word written once, when its last byte (j mod 8 = 7, or j = 36) is out.
//
// Cycles a job: 1,849 pixels, 2 cycles from the read to kpa_blur's input, its latency of 42,
// and one for the last write: start_i to done_o 1,895 cycles. One job at a time.
module kpa_describe_blur (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        start_i,    // accepted when !busy_o
  input  logic        bank_i,
  input  logic [2:0]  align_i,    // byte offset of raw row 0, column 0 in its first word
  input  logic [2:0]  stride_i,   // the level's row stride mod 8
  output logic        busy_o,
  output logic        done_o,     // one pulse: the job's last blurred word is written
  // Raw window memory read (read latency 1).
  output logic        raw_re_o,
  output logic [9:0]  raw_raddr_o,
  input  logic [63:0] raw_rdata_i,
  // Blurred window memory write.
  output logic        win_we_o,
  output logic [8:0]  win_waddr_o,
  output logic [63:0] win_wdata_o
);

  localparam int unsigned RawSide = 43;  // 2 * (18 + 3) + 1
  localparam int unsigned WinSide = 37;  // 2 * 18 + 1

  // ------------------------------------------------------------------------------------------
  // Reads: raw pixel (r, c), one a clock.
  // ------------------------------------------------------------------------------------------
  logic       run_q, start_q, bank_q;
  logic [5:0] r_q, c_q;
  logic [2:0] ar_q, stride_q;  // a_r of row r_q, the stride mod 8
  logic [5:0] pos;             // byte position of (r, c) in the row's words: a_r + c

  assign pos = 6'(ar_q) + c_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      run_q   <= 1'b0;
      start_q <= 1'b0;
      r_q     <= '0;
      c_q     <= '0;
    end else begin
      start_q <= start_i && !busy_o;
      if (start_i && !busy_o) begin
        run_q <= 1'b1;
        r_q   <= '0;
        c_q   <= '0;
      end else if (run_q) begin
        if (c_q == 6'(RawSide - 1)) begin
          c_q <= '0;
          r_q <= r_q + 1'b1;
          if (r_q == 6'(RawSide - 1)) run_q <= 1'b0;
        end else begin
          c_q <= c_q + 1'b1;
        end
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (start_i && !busy_o) begin
      bank_q   <= bank_i;
      ar_q     <= align_i;
      stride_q <= stride_i;
    end else if (run_q && c_q == 6'(RawSide - 1)) begin
      ar_q <= ar_q + stride_q;
    end
  end

  assign raw_re_o    = run_q;
  assign raw_raddr_o = {bank_q, r_q, pos[5:3]};

  // Stage 1: the word (RAM output) and the byte to take; stage 2: the pixel, into kpa_blur.
  logic       v1_q, v2_q;
  logic [2:0] sel1_q;
  logic [7:0] pix2_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v1_q <= 1'b0;
      v2_q <= 1'b0;
    end else begin
      v1_q <= run_q;
      v2_q <= v1_q;
    end
  end

  always_ff @(posedge clk_i) begin
    sel1_q <= pos[2:0];
    pix2_q <= raw_rdata_i[8 * sel1_q +: 8];
  end

  logic        b_valid;
  logic [10:0] b_x, b_y;
  logic [7:0]  b_pix;

  kpa_blur #(.MaxWidth(RawSide)) u_blur (
    .clk_i,
    .rst_ni,
    .frame_start_i(start_q),
    .width_i      (11'(RawSide)),
    .height_i     (11'(RawSide)),
    .pix_valid_i  (v2_q),
    .pix_i        (pix2_q),
    .out_valid_o  (b_valid),
    .out_x_o      (b_x),
    .out_y_o      (b_y),
    .out_pix_o    (b_pix)
  );

  // ------------------------------------------------------------------------------------------
  // Writes: blurred pixel (i, j) into byte j mod 8 of the word being packed.
  // ------------------------------------------------------------------------------------------
  logic [5:0]  i_q, j_q;
  logic [63:0] pack_q, packed_word;
  logic        we_q, done_q, job_q;
  logic [8:0]  waddr_q;
  logic [7:0]  row6_q;  // 6i

  always_comb begin
    packed_word = pack_q;
    packed_word[8 * j_q[2:0] +: 8] = b_pix;
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      i_q    <= '0;
      j_q    <= '0;
      row6_q <= '0;
      we_q   <= 1'b0;
      done_q <= 1'b0;
      job_q  <= 1'b0;
    end else begin
      we_q   <= b_valid && (j_q[2:0] == 3'd7 || j_q == 6'(WinSide - 1));
      done_q <= b_valid && i_q == 6'(WinSide - 1) && j_q == 6'(WinSide - 1);
      if (start_i && !busy_o) begin
        job_q  <= 1'b1;
        i_q    <= '0;
        j_q    <= '0;
        row6_q <= '0;
      end else if (b_valid) begin
        if (j_q == 6'(WinSide - 1)) begin
          j_q    <= '0;
          i_q    <= i_q + 1'b1;
          row6_q <= row6_q + 8'd6;
          if (i_q == 6'(WinSide - 1)) job_q <= 1'b0;
        end else begin
          j_q <= j_q + 1'b1;
        end
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (b_valid) begin
      pack_q  <= packed_word;
      waddr_q <= {bank_q, row6_q + 8'(j_q[5:3])};
    end
  end

  assign win_we_o    = we_q;
  assign win_waddr_o = waddr_q;
  assign win_wdata_o = pack_q;
  assign done_o      = done_q;
  assign busy_o      = job_q || done_q;

`ifndef SYNTHESIS
  // kpa_blur's outputs are the interior, in raster order: (i + 3, j + 3).
  a_out_pos: assert property (@(posedge clk_i) disable iff (!rst_ni)
      b_valid |-> job_q && b_x == 11'(j_q) + 11'd3 && b_y == 11'(i_q) + 11'd3);
  // A raw row's 43 pixels lie within its 8 words of memory.
  a_raw_words: assert property (@(posedge clk_i) disable iff (!rst_ni)
      run_q |-> pos <= 6'd49);
  a_one_job: assert property (@(posedge clk_i) disable iff (!rst_ni)
      start_i |-> !busy_o);
`endif

endmodule
