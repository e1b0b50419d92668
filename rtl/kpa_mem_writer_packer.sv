// kpa_mem_writer_packer: packs a byte stream, addressed byte by byte, into 64-bit words with byte
// strobes for the memory writer (rtl/kpa_mem_writer.sv). The address is AddrWidth bits: in the
// top, a byte offset in the stream's buffer (the writer adds the buffer's address at AW).
//
// A byte whose word differs from the word being filled first sends that word on (one word a
// cycle at most, so a word leaves when the next word's first byte arrives); flush_i (a pulse
// after the last byte, never with a byte) sends the partial word with close_o, or close_o
// alone when no word is pending, so that the burst builder closes its burst. Raster streams
// fill words in address order; any order within a word is allowed.
module kpa_mem_writer_packer #(
  parameter int unsigned AddrWidth = 64
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        in_valid_i,
  input  logic [AddrWidth-1:0] in_addr_i,
  input  logic [7:0]  in_byte_i,
  input  logic        flush_i,
  output logic        out_valid_o,   // a word
  output logic        out_close_o,   // close the burst (after the word, if any)
  output logic [AddrWidth-4:0] out_waddr_o,
  output logic [63:0] out_data_o,
  output logic [7:0]  out_strb_o,
  output logic        pending_o      // a partial word is held
);

  logic        cur_valid_q;
  logic [AddrWidth-4:0] cur_waddr_q;
  logic [63:0] cur_data_q;
  logic [7:0]  cur_strb_q;
  logic        other_word;

  assign other_word  = cur_valid_q && (in_addr_i[AddrWidth-1:3] != cur_waddr_q);
  assign out_valid_o = (in_valid_i && other_word) || (flush_i && cur_valid_q);
  assign out_close_o = flush_i;
  assign out_waddr_o = cur_waddr_q;
  assign out_data_o  = cur_data_q;
  assign out_strb_o  = cur_strb_q;
  assign pending_o   = cur_valid_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      cur_valid_q <= 1'b0;
      cur_waddr_q <= '0;
      cur_data_q  <= '0;
      cur_strb_q  <= '0;
    end else if (flush_i) begin
      cur_valid_q <= 1'b0;
    end else if (in_valid_i) begin
      cur_valid_q <= 1'b1;
      cur_waddr_q <= in_addr_i[AddrWidth-1:3];
      if (!cur_valid_q || other_word) begin
        cur_strb_q <= 8'(1) << in_addr_i[2:0];
        cur_data_q <= 64'(in_byte_i) << {in_addr_i[2:0], 3'b000};
      end else begin
        cur_strb_q[in_addr_i[2:0]]            <= 1'b1;
        cur_data_q[8*in_addr_i[2:0] +: 8] <= in_byte_i;
      end
    end
  end

`ifndef SYNTHESIS
  a_flush_alone: assert property (@(posedge clk_i) disable iff (!rst_ni)
      flush_i |-> !in_valid_i);
  // No byte is written twice into one word (raster streams never revisit an address).
  a_no_rewrite: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i && cur_valid_q && !other_word |-> !cur_strb_q[in_addr_i[2:0]]);
`endif

endmodule
