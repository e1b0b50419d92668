// kpa_frame_reader: reads a width x height frame of bytes from memory (contiguous, row stride
// width, any byte alignment) through the AXI4 read channels and streams it out as AXI4-Stream
// video (tuser on the first pixel, tlast on the last pixel of every line), for
// INPUT.FROM_MEMORY = 1 of the kpa_accel top.
//
// Read bursts of up to MaxBeats beats (ARSIZE 3), never across a 4 KiB boundary, issued only
// while the word FIFO has room for every word requested and not yet taken (credit), so R is
// always ready. Words are unpacked to one pixel a cycle.
//
// Timing: the next burst's length is a register, computed the cycle after the request address
// or the words left change (a request leaves AR at least a cycle after the one before, so no
// burst waits for it), and the credit is one counter of free FIFO words. The position in the
// frame comes from kpa_raster_pos, whose last column and row are flip-flops.
module kpa_frame_reader #(
  parameter int unsigned FifoDepth = 32,
  parameter int unsigned MaxBeats  = 16,
  localparam int unsigned CoordWidth = 11,
  localparam int unsigned Usage = $clog2(FifoDepth + 1),
  localparam int unsigned LenWidth = $clog2(MaxBeats + 1)
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic                  start_i,     // one pulse; the inputs below are held until idle
  input  logic [63:0]           addr_i,
  input  logic [CoordWidth-1:0] width_i,     // at least 2
  input  logic [CoordWidth-1:0] height_i,    // at least 1
  input  logic [31:0]           bytes_i,     // width x height
  // AXI4 read channels.
  output logic                  arvalid_o,
  input  logic                  arready_i,
  output logic [63:0]           araddr_o,
  output logic [7:0]            arlen_o,
  input  logic                  rvalid_i,
  output logic                  rready_o,
  input  logic [63:0]           rdata_i,
  // Video out.
  output logic                  m_valid_o,
  input  logic                  m_ready_i,
  output logic [7:0]            m_data_o,
  output logic                  m_user_o,
  output logic                  m_last_o,
  output logic                  busy_o
);

  logic                  ar_pend_q;
  logic [60:0]           wa_q;             // next word to request
  logic [31:0]           words_left_q;     // words not yet requested
  logic [Usage-1:0]      inflight_q;       // words requested, not yet received
  logic [Usage-1:0]      free_q;           // FifoDepth - inflight_q - FIFO usage
  logic [63:0]           araddr_q;
  logic [7:0]            arlen_q;
  logic [2:0]            off_q;            // byte of the head word
  logic                  first_q, busy_q, sending_q;
  logic [Usage-1:0]      usage;
  logic                  fifo_valid, fifo_ready, pop;
  logic [63:0]           fifo_data;
  logic [LenWidth-1:0]   len_d, len_q;     // beats of the next burst (0: none left)
  logic                  len_ok_q;         // len_q is of the current wa_q and words_left_q
  logic [9:0]            to_page;          // words to the next 4 KiB boundary, 1..512
  logic                  last_col, last_row, last_px;
  logic                  issue, fire;

  // The next burst: min(words left, MaxBeats, words to the page end).
  assign to_page = 10'd512 - {1'b0, wa_q[8:0]};
  always_comb begin
    len_d = LenWidth'(MaxBeats);
    if (to_page < 10'(MaxBeats)) len_d = LenWidth'(to_page);
    if (words_left_q < 32'(MaxBeats) && LenWidth'(words_left_q) < len_d) begin
      len_d = LenWidth'(words_left_q);
    end
  end

  assign issue = busy_q && !ar_pend_q && len_ok_q && (len_q != '0) &&
                 (free_q >= Usage'(len_q));

  always_ff @(posedge clk_i) begin
    len_q <= len_d;
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q       <= 1'b0;
      sending_q    <= 1'b0;
      ar_pend_q    <= 1'b0;
      len_ok_q     <= 1'b0;
      wa_q         <= '0;
      words_left_q <= '0;
      inflight_q   <= '0;
      free_q       <= Usage'(FifoDepth);
      araddr_q     <= '0;
      arlen_q      <= '0;
      off_q        <= '0;
      first_q      <= 1'b0;
    end else begin
      len_ok_q <= !(start_i || issue);
      if (start_i) begin
        busy_q       <= 1'b1;
        sending_q    <= 1'b1;
        wa_q         <= addr_i[63:3];
        words_left_q <= (32'(addr_i[2:0]) + bytes_i + 32'd7) >> 3;
        off_q        <= addr_i[2:0];
        first_q      <= 1'b1;
      end else begin
        if (issue) begin
          ar_pend_q    <= 1'b1;
          araddr_q     <= {wa_q, 3'b000};
          arlen_q      <= 8'(len_q) - 8'd1;
          wa_q         <= wa_q + 61'(len_q);
          words_left_q <= words_left_q - 32'(len_q);
        end else if (ar_pend_q && arready_i) begin
          ar_pend_q <= 1'b0;
        end
        if (fire) begin
          off_q   <= off_q + 1'b1;
          first_q <= 1'b0;
          if (last_px) sending_q <= 1'b0;
        end
        if (busy_q && !sending_q && inflight_q == '0 && !ar_pend_q) busy_q <= 1'b0;
      end
      // A word leaves the count in flight as it enters the FIFO, and frees its place as it
      // leaves the FIFO.
      inflight_q <= inflight_q + (issue ? Usage'(len_q) : '0) - Usage'(rvalid_i);
      free_q     <= free_q - (issue ? Usage'(len_q) : '0) + Usage'(pop);
    end
  end

  // Position of the next pixel out; its last column ends a line, its last pixel the frame.
  kpa_raster_pos #(.CoordWidth(CoordWidth)) u_pos (
    .clk_i,
    .rst_ni,
    .width_i,
    .height_i,
    .start_i,
    .advance_i (fire),
    // Only the flags are used here.
    /* verilator lint_off PINCONNECTEMPTY */
    .x_o       (),
    .x_p1_o    (),
    .y_o       (),
    /* verilator lint_on PINCONNECTEMPTY */
    .last_col_o(last_col),
    .last_row_o(last_row)
  );
  assign last_px = last_col && last_row;

  // The credit above keeps the FIFO from filling: R is always taken.
  assign rready_o = 1'b1;

  kpa_fifo #(.Width(64), .Depth(FifoDepth), .CreditOnly(1'b1)) u_words (
    .clk_i,
    .rst_ni,
    .in_valid_i (rvalid_i),
    .in_ready_o (fifo_ready),
    .in_data_i  (rdata_i),
    .out_valid_o(fifo_valid),
    .out_ready_i(pop),
    .out_data_o (fifo_data),
    .usage_o    (usage)
  );

  assign m_valid_o = sending_q && fifo_valid;
  assign m_data_o  = fifo_data[8*off_q +: 8];
  assign m_user_o  = first_q;
  assign m_last_o  = last_col;
  assign fire      = m_valid_o && m_ready_i;
  assign pop       = fire && (off_q == 3'd7 || last_px);
  assign arvalid_o = ar_pend_q;
  assign araddr_o  = araddr_q;
  assign arlen_o   = arlen_q;
  assign busy_o    = busy_q;

`ifndef SYNTHESIS
  a_ar_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      arvalid_o && !arready_i |=> arvalid_o && $stable({araddr_o, arlen_o}));
  a_ar_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      arvalid_o |-> 32'(araddr_o[11:3]) + 32'(arlen_o) < 512);
  a_no_unasked_data: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rvalid_i |-> inflight_q != '0);
  // The credit keeps the FIFO from filling.
  a_r_room: assert property (@(posedge clk_i) disable iff (!rst_ni) rvalid_i |-> fifo_ready);
  a_start_idle: assert property (@(posedge clk_i) disable iff (!rst_ni)
      start_i |-> !busy_q && 32'(width_i) * 32'(height_i) == bytes_i);
  // The registered length and credit are the plain arithmetic.
  int unsigned len_ref;
  always_comb begin
    len_ref = words_left_q;
    if (len_ref > MaxBeats) len_ref = MaxBeats;
    if (len_ref > 32'(to_page)) len_ref = 32'(to_page);
  end
  a_len: assert property (@(posedge clk_i) disable iff (!rst_ni)
      len_ok_q |-> 32'(len_q) == len_ref);
  a_credit: assert property (@(posedge clk_i) disable iff (!rst_ni)
      32'(free_q) + 32'(inflight_q) + 32'(usage) == 32'(FifoDepth));
  // Every word read is sent: the frame's last pixel empties the FIFO.
  a_words_used: assert property (@(posedge clk_i) disable iff (!rst_ni)
      busy_q && !sending_q |-> words_left_q == '0 && !fifo_valid);
  a_out_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      m_valid_o && !m_ready_i |=> m_valid_o && $stable({m_data_o, m_user_o, m_last_o}));
`endif

endmodule
